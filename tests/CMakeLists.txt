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

# fracpipe_stage_tests(STAGE LIB): in tests/STAGE/, unit_*.cpp become one executable
# STAGE_unit_tests (label unit); verification_*, validation_*, stability_*, integration_*
# files one executable each with that label; files named *_slow.cpp are labelled KIND_slow
# (left out by the default ctest run, -LE slow).
function(fracpipe_stage_tests stage lib)
  file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit_*.cpp)
  if(unit_sources)
    fracpipe_test(${stage}_unit_tests SOURCES ${unit_sources} LIBS ${lib} LABELS unit)
    target_compile_options(${stage}_unit_tests PRIVATE -Wall -Wextra)
  endif()
  foreach(kind verification validation stability integration)
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${kind}_*.cpp)
    foreach(src ${sources})
      get_filename_component(stem ${src} NAME_WE)
      # One label per test: gtest_discover_tests writes PROPERTIES unquoted, so a list
      # (verification;slow) would lose all but its first item. "verification_slow" still
      # matches both `ctest -L verification` and `ctest -LE slow` (regular expressions).
      set(labels ${kind})
      set(timeout 1800)
      if(stem MATCHES "_slow$")
        set(labels ${kind}_slow)
        set(timeout 7200)  # the chapter 3 two-cluster trend: 30 runs, about an hour on one core
      endif()
      fracpipe_test(${stage}_${stem} SOURCES ${src} LIBS ${lib} LABELS ${labels} TIMEOUT ${timeout})
      target_compile_options(${stage}_${stem} PRIVATE -Wall -Wextra)
    endforeach()
  endforeach()
endfunction()

add_subdirectory(common)
add_subdirectory(fracsim)
foreach(stage flow mapper assim workflows)
  if(TARGET ${stage}_lib AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
