# gpu_check: the LLaMA + LoRA path on one device and dtype, compared with transformers +
# peft on the GPU machine by run_gpu_checks.sh (bench/README.md#gpu-the-cuda-path). It
# builds against a CPU libtorch too (the default build, the script's --cpu-dry-run); with
# a CUDA libtorch it also reads the CUDA caching allocator's peak (MG_GPU_CHECK_CUDA).
add_executable(gpu_check gpu_check.cpp)
target_link_libraries(gpu_check PRIVATE mg_trainer_llama mg_warnings)
mg_link_runtime(gpu_check)
mg_use_torch(gpu_check)
if(TORCH_CUDA_LIBRARIES)
  target_compile_definitions(gpu_check PRIVATE MG_GPU_CHECK_CUDA=1)
  # c10/cuda headers include the CUDA runtime's; libtorch's CMake files found the toolkit
  if(NOT CUDAToolkit_INCLUDE_DIRS)
    find_package(CUDAToolkit QUIET)
  endif()
  if(CUDAToolkit_INCLUDE_DIRS)
    target_include_directories(gpu_check SYSTEM PRIVATE ${CUDAToolkit_INCLUDE_DIRS})
  endif()
endif()
