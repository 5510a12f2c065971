find_package(GTest REQUIRED)
include(GoogleTest)

# fracpipe_test(NAME SOURCES a.cpp b.cpp LIBS lib LABELS unit [TIMEOUT s])
# One executable per test file group; each test case becomes its own CTest test carrying
# the labels (spelled LABELS: CTest ignores LABEL).
function(fracpipe_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_compile_definitions(${name} PRIVATE
    FRACPIPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FRACPIPE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  gtest_discover_tests(${name} TEST_PREFIX "${name}." PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(common)
add_subdirectory(fracsim)
foreach(stage flow mapper assim workflows)
  if(TARGET ${stage}_lib AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
