# What every library stands on: errors, logging, JSON, hashing, atomic files, progress,
# threads, strings, seeded random streams, build information. No libtorch, no HDF5, no
# MPI; SHA-256 is OpenSSL's (libcrypto).
mg_component(core DEPS spdlog::spdlog Threads::Threads OpenSSL::Crypto)

# Build information (core/build_info.h), fixed at configure time. A commit or a checkout
# re-runs the configure step (HEAD and the branch's ref are configure dependencies);
# edits made after configuring are not noticed until then.
set(MG_GIT_COMMIT unknown)
find_package(Git QUIET)
if(GIT_FOUND)
  function(mg_git out)
    execute_process(COMMAND ${GIT_EXECUTABLE} ${ARGN} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                    OUTPUT_VARIABLE text RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(NOT rc EQUAL 0)
      set(text "")
    endif()
    set(${out} "${text}" PARENT_SCOPE)
  endfunction()
  mg_git(top rev-parse --show-toplevel)
  # Only this repository's own checkout counts, not a repository it happens to sit in.
  if(top AND EXISTS "${top}" AND EXISTS "${CMAKE_SOURCE_DIR}")
    file(REAL_PATH "${top}" top_real)
    file(REAL_PATH "${CMAKE_SOURCE_DIR}" src_real)
  endif()
  if(top AND top_real STREQUAL src_real)
    mg_git(commit rev-parse --short=12 HEAD)
    if(commit)
      set(MG_GIT_COMMIT ${commit})
      mg_git(changes status --porcelain)
      if(changes)
        string(APPEND MG_GIT_COMMIT -dirty)
      endif()
      mg_git(ref rev-parse --symbolic-full-name HEAD)
      foreach(name HEAD ${ref} packed-refs)
        mg_git(path rev-parse --git-path ${name})
        get_filename_component(path "${path}" ABSOLUTE BASE_DIR ${CMAKE_SOURCE_DIR})
        if(EXISTS "${path}")
          set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${path}")
        endif()
      endforeach()
    endif()
  endif()
endif()
set(MG_TORCH_VERSION unknown)
if(Torch_VERSION)
  set(MG_TORCH_VERSION ${Torch_VERSION})
endif()
set(MG_TORCH_VERSION ${MG_TORCH_VERSION} PARENT_SCOPE)  # the --version test checks it
# Only a CUDA build of libtorch exports its CUDA libraries.
if(TORCH_CUDA_LIBRARIES)
  set(MG_TORCH_CUDA true)
else()
  set(MG_TORCH_CUDA false)
endif()
configure_file(build_info.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp @ONLY)
target_sources(mg_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
