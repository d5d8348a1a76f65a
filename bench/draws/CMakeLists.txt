# libtorch's CPU random draws reproduced without dispatch (trainer/runtime/torch_draws.h)
# against torch's own ops, at the demo's shapes, in the same invocation.
add_executable(bench_draws bench_draws.cpp)
target_link_libraries(bench_draws PRIVATE mg_trainer_runtime mg_warnings)
mg_use_torch(bench_draws)
mg_link_runtime(bench_draws)
