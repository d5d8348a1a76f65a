# Peak memory of one LoRA fine-tuning step on a LLaMA-7B-shaped random bf16 checkpoint
# in the memory modes (activation checkpointing, int8 frozen projections), each mode in
# its own child process.
add_executable(memory_bench memory_bench.cpp)
target_link_libraries(memory_bench PRIVATE mg_trainer_llama mg_warnings)
mg_link_runtime(memory_bench)
mg_use_torch(memory_bench)
