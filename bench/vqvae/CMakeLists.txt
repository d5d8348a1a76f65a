# Paper-size VQ-VAE: training windows/s and tokenize clips/s against a PyTorch eager run
# of the same model (torch_baseline.py, python3-torch) in the same invocation.
add_executable(bench_vqvae ${CMAKE_CURRENT_SOURCE_DIR}/bench_vqvae.cpp)
target_link_libraries(bench_vqvae PRIVATE mg_trainer_vqvae mg_warnings)
target_compile_definitions(bench_vqvae PRIVATE MOTIONGPT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
mg_link_runtime(bench_vqvae)
mg_use_torch(bench_vqvae)
