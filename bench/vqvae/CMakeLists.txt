# Paper-size VQ-VAE: training windows/s and tokenize clips/s against a PyTorch eager run
# of the same model (torch_baseline.py, python3-torch) in the same invocation.
# OBJECT library: position-independent, so it reuses the shared precompiled torch header.
add_library(bench_vqvae_objs OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/bench_vqvae.cpp)
target_link_libraries(bench_vqvae_objs PUBLIC mg_trainer_vqvae PRIVATE mg_warnings)
target_compile_definitions(bench_vqvae_objs PRIVATE MOTIONGPT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
mg_use_torch(bench_vqvae_objs)
add_executable(bench_vqvae $<TARGET_OBJECTS:bench_vqvae_objs>)
target_link_libraries(bench_vqvae PRIVATE mg_trainer_vqvae)
mg_link_runtime(bench_vqvae)
