# MotionGPT in C++ — top-level build.
#
# One library per top-level folder: pipeline -> trainer -> {checkpoints, dataprep} -> core.
# Each library is made of *components*: every subfolder with a CMakeLists.txt is one
# static library (`mg_<library>_<component>`), so a change in one component only
# rebuilds that component and what links it. See README "Architecture".
cmake_minimum_required(VERSION 3.18)
project(motiongpt LANGUAGES C CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
# Release-quality speed, asserts kept on (NDEBUG off): internal invariants stay checked.
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1")

option(MOTIONGPT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MOTIONGPT_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(MOTIONGPT_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# The GPU machine's build (bench/gpu/run_gpu_checks.sh): only core, safetensors, npy,
# runtime, llama and bench/gpu's gpu_check, so MPI, HDF5, yaml-cpp and SentencePiece are
# neither needed nor looked for. Off: the whole project, as always.
option(MOTIONGPT_GPU_CHECK_ONLY "Configure only the LLaMA/LoRA libraries and bench/gpu" OFF)
set(MOTIONGPT_FIXTURES "${CMAKE_SOURCE_DIR}/../shared/fixtures" CACHE PATH
    "Folder with the shared fixtures (tests skip when it is absent)")

find_package(Threads REQUIRED)
find_package(Torch REQUIRED)
# libtorch's at::parallel_for is a header template whose OpenMP loop is compiled in the
# caller's translation unit: without -fopenmp our own kernels' loops run on one thread
# (docs/architecture.md#cpu-runtime). Debian's libtorch uses GCC's libgomp, as this does.
find_package(OpenMP REQUIRED COMPONENTS CXX)
if(NOT MOTIONGPT_GPU_CHECK_ONLY)
  find_package(MPI REQUIRED COMPONENTS C)
  find_package(HDF5 REQUIRED COMPONENTS C)
endif()
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(spdlog REQUIRED)
if(NOT MOTIONGPT_GPU_CHECK_ONLY)
  find_package(yaml-cpp REQUIRED)
endif()
# libzip through pkg-config: Debian's libzip CMake package also imports its command-line
# tools, which libzip-dev does not install.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
if(NOT MOTIONGPT_GPU_CHECK_ONLY)
find_library(SENTENCEPIECE_LIB sentencepiece REQUIRED)
find_library(SENTENCEPIECE_TRAIN_LIB sentencepiece_train REQUIRED)
find_path(SENTENCEPIECE_INCLUDE sentencepiece_processor.h REQUIRED)

add_library(mg_sentencepiece INTERFACE)
target_link_libraries(mg_sentencepiece INTERFACE ${SENTENCEPIECE_LIB} ${SENTENCEPIECE_TRAIN_LIB})
target_include_directories(mg_sentencepiece INTERFACE ${SENTENCEPIECE_INCLUDE})

add_library(mg_hdf5 INTERFACE)
target_link_libraries(mg_hdf5 INTERFACE ${HDF5_C_LIBRARIES})
target_include_directories(mg_hdf5 INTERFACE ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(mg_hdf5 INTERFACE ${HDF5_C_DEFINITIONS})
endif()

# Unity builds: each target's sources compile in batches of 8 as one translation unit,
# so the libtorch templates every file uses are instantiated and compiled once a batch
# instead of once a file (docs/architecture.md#unity-builds). -DCMAKE_UNITY_BUILD=OFF
# gives one unit per file. Names at file scope (anonymous namespaces included) must
# therefore be unique within a target.
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()

# Warnings for our code only.
add_library(mg_warnings INTERFACE)
target_compile_options(mg_warnings INTERFACE -Wall -Wextra -Wno-unused-parameter)

# libtorch: every TU that includes <torch/torch.h> is slow to compile (figure: bench/README.md),
# so they share one precompiled header. Components that use torch call mg_use_torch(<target>).
add_library(mg_torch_pch STATIC ${CMAKE_SOURCE_DIR}/trainer/torch_pch.cpp)
target_link_libraries(mg_torch_pch PUBLIC ${TORCH_LIBRARIES} OpenMP::OpenMP_CXX)
target_compile_options(mg_torch_pch PUBLIC ${TORCH_CXX_FLAGS_LIST})
target_precompile_headers(mg_torch_pch PRIVATE <torch/torch.h>)
function(mg_use_torch target)
  # OpenMP as for the header: the precompiled <torch/torch.h> must see the same _OPENMP.
  target_link_libraries(${target} PUBLIC ${TORCH_LIBRARIES} OpenMP::OpenMP_CXX)
  target_precompile_headers(${target} REUSE_FROM mg_torch_pch)
  # An executable's sources default to -fPIE, with which gcc refuses the -fPIC header:
  # compile them -fPIC like it (a PIE links from PIC objects).
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "EXECUTABLE")
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE OFF)
    target_compile_options(${target} PRIVATE -fPIC)
  endif()
endfunction()

# mg_component(NAME <lib>_<component> SOURCES... DEPS ...): a static library of one
# component, with the repository root as include root (#include "dataprep/npy/npy.h").
function(mg_component name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_library(mg_${name} STATIC ${srcs})
  target_include_directories(mg_${name} PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(mg_${name} PUBLIC ${ARG_DEPS} PRIVATE mg_warnings)
endfunction()

# Every subfolder of a library folder that has a CMakeLists.txt is a component.
function(mg_add_components dir)
  file(GLOB children RELATIVE ${CMAKE_SOURCE_DIR}/${dir} ${CMAKE_SOURCE_DIR}/${dir}/*)
  list(SORT children)
  foreach(child ${children})
    if(EXISTS ${CMAKE_SOURCE_DIR}/${dir}/${child}/CMakeLists.txt)
      add_subdirectory(${dir}/${child})
    endif()
  endforeach()
endfunction()

add_subdirectory(core)
if(MOTIONGPT_GPU_CHECK_ONLY)
  foreach(dir dataprep/npy checkpoints/safetensors trainer/runtime trainer/llama bench/gpu)
    add_subdirectory(${dir})
  endforeach()
  return()
endif()
mg_add_components(dataprep)
mg_add_components(checkpoints)
mg_add_components(trainer)
add_subdirectory(pipeline)

if(MOTIONGPT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(MOTIONGPT_BUILD_BENCH AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
