# Test suites: one folder per component (tests/<library>_<component>/ or tests/e2e/).
# mg_test(<name> LABELS unit|integration|mpi DEPS <targets> [SOURCES ...] [TIMEOUT s]
# [COST c]) builds one GoogleTest executable from the folder's *.cpp and registers its
# cases with CTest (a high COST starts a long case first, beside the short ones).
# Tests find the shared fixtures through MOTIONGPT_FIXTURES and the built CLI through
# MOTIONGPT_BIN when they are set, else through the configure-time paths compiled into
# mg_test_common; tests/common/ holds helpers (fixture lookup, temp dirs, python oracles).
add_library(mg_test_common STATIC ${CMAKE_CURRENT_SOURCE_DIR}/common/test_env.cpp
                                   ${CMAKE_CURRENT_SOURCE_DIR}/common/metrics_csv.cpp)
target_include_directories(mg_test_common PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(mg_test_common PUBLIC GTest::gtest mg_core)
target_compile_definitions(mg_test_common PRIVATE
    MOTIONGPT_FIXTURES_DEFAULT="${MOTIONGPT_FIXTURES}"
    MOTIONGPT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    MOTIONGPT_BIN_DEFAULT="$<TARGET_FILE:motiongpt>")

# mg_mpi_test(<exe> PREFIX <test name prefix> SOURCES ... DEPS ...): GoogleTest cases run
# on every rank of `mpirun -np 2` and `-np 3` (tests <prefix>_np2, <prefix>_np3, label mpi;
# CI runs as root, hence --allow-run-as-root), with the main() of common/mpi_test_main.h.
add_library(mg_test_mpi_main STATIC ${CMAKE_CURRENT_SOURCE_DIR}/common/mpi_test_main.cpp)
target_include_directories(mg_test_mpi_main PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(mg_test_mpi_main PUBLIC GTest::gtest mg_trainer_distributed PRIVATE mg_warnings)

function(mg_mpi_test name)
  cmake_parse_arguments(ARG "" "PREFIX" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} mg_test_mpi_main mg_warnings)
  foreach(np 2 3)
    add_test(NAME ${ARG_PREFIX}_np${np}
             COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -np ${np} $<TARGET_FILE:${name}>)
    set_tests_properties(${ARG_PREFIX}_np${np} PROPERTIES LABELS mpi TIMEOUT 120 ENVIRONMENT "OMP_NUM_THREADS=1")
  endforeach()
endfunction()

function(mg_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT;COST" "LABELS;DEPS;SOURCES" ${ARGN})
  if(ARG_SOURCES)
    set(srcs ${ARG_SOURCES})
  else()
    file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  endif()
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} mg_test_common GTest::gtest_main mg_warnings)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  if(NOT ARG_COST)
    set(ARG_COST 0)
  endif()
  gtest_discover_tests(${name}
      DISCOVERY_MODE PRE_TEST
      DISCOVERY_TIMEOUT 60
      # One variable only: gtest_discover_tests flattens PROPERTIES, so a list value
      # would reach the tests as its first element alone.
      PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT} COST ${ARG_COST}
                 ENVIRONMENT "MOTIONGPT_FIXTURES=${MOTIONGPT_FIXTURES}")
endfunction()

file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT children)
foreach(child ${children})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
    add_subdirectory(${child})
  endif()
endforeach()
