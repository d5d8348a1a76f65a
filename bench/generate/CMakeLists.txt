# Generation throughput: batched KV-cache sampling vs the same sampler re-running the
# whole prefix every step (use_cache = false), at batch 1 and 16.
add_executable(bench_generate bench_generate.cpp)
target_link_libraries(bench_generate PRIVATE mg_trainer_generate mg_trainer_llama mg_warnings)
mg_use_torch(bench_generate)
mg_link_runtime(bench_generate)
