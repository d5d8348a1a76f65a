# Instruction-building throughput with the real LLaMA tokenizer on a HumanML3D-sized
# dataset (24,844 motions x 4 tasks), against bare SentencePiece encoding of the same
# texts (the floor: two encodes per example) measured in the same invocation.
add_executable(bench_instruct bench_instruct.cpp)
target_link_libraries(bench_instruct PRIVATE mg_dataprep_instruct mg_warnings)
target_compile_definitions(bench_instruct PRIVATE MOTIONGPT_FIXTURES_DEFAULT="${MOTIONGPT_FIXTURES}")
