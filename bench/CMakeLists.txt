# Benchmarks: one folder per benchmark, each with its own CMakeLists.txt. They print
# tables of ratios against a baseline measured in the same invocation (never timed
# unit tests). Run them from the build tree: bench/<name>/<exe>.
file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT children)
foreach(child ${children})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
    add_subdirectory(${child})
  endif()
endforeach()
