# libFuzzer target for parse_safetensors_header (configure with clang and
# -DMOTIONGPT_FUZZ=ON; see fuzz_safetensors_header.cpp for how to run it). The parser,
# the JSON parser and mg::Error are compiled in here, so every line the fuzzer reaches
# is instrumented for coverage, ASan and UBSan.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MOTIONGPT_FUZZ=ON needs clang for libFuzzer: configure with "
                      "-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14")
endif()
set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
add_executable(fuzz_safetensors_header
    fuzz_safetensors_header.cpp
    ${CMAKE_SOURCE_DIR}/checkpoints/safetensors/header.cpp
    ${CMAKE_SOURCE_DIR}/checkpoints/safetensors/dtype.cpp
    ${CMAKE_SOURCE_DIR}/core/json.cpp
    ${CMAKE_SOURCE_DIR}/core/utf8.cpp
    ${CMAKE_SOURCE_DIR}/core/error.cpp)
target_include_directories(fuzz_safetensors_header PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_options(fuzz_safetensors_header PRIVATE ${fuzz_flags} -g -O1)
target_link_options(fuzz_safetensors_header PRIVATE ${fuzz_flags})
