# LLaMA + LoRA benchmarks: training step vs PyTorch eager, KV-cache generation vs
# recomputing the prefix, peak RSS when loading a ~1B-parameter bf16 checkpoint.
add_executable(llama_bench llama_bench.cpp)
target_link_libraries(llama_bench PRIVATE mg_trainer_llama mg_warnings)
mg_link_runtime(llama_bench)
mg_use_torch(llama_bench)
target_compile_definitions(llama_bench PRIVATE MG_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
