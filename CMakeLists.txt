cmake_minimum_required(VERSION 3.25)
project(fracpipe VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

# -DSANITIZE=address,undefined builds everything with those sanitizers (CI runs the unit
# tests so).
set(SANITIZE "" CACHE STRING "Comma-separated sanitizers, e.g. address,undefined")
if(SANITIZE)
  add_compile_options(-fsanitize=${SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SANITIZE})
endif()

macro(require_package name debian)
  find_package(${name} ${ARGN})
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR "${name} not found: install Debian's ${debian} (./setup.sh does)")
  endif()
endmacro()

require_package(Eigen3 libeigen3-dev 3.3 NO_MODULE)
require_package(CHOLMOD libsuitesparse-dev)
require_package(yaml-cpp libyaml-cpp-dev)
require_package(HDF5 libhdf5-dev COMPONENTS C)
require_package(CLI11 libcli11-dev)
require_package(spdlog libspdlog-dev)
require_package(fmt libfmt-dev)
require_package(nlohmann_json nlohmann-json3-dev)
require_package(Threads libc6-dev)

# Version string recorded in every output: project version plus the git commit, taken at
# build time by cmake/version.cmake (common/CMakeLists.txt), so it follows new commits.

add_subdirectory(common)
add_subdirectory(fracsim)
# Stages that are being built up (issue 4 onward) join when their folder exists.
foreach(stage flow mapper assim workflows)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()

# What the quickstart pipeline runs (setup.sh builds only this; the README's test command
# builds the rest): the four executables and the OpenFOAM solver.
add_custom_target(pipeline)
add_dependencies(pipeline fracsim mapper assim workflow)
if(TARGET fracpipeDarcyFoam)
  add_dependencies(pipeline fracpipeDarcyFoam)
endif()

option(FRACPIPE_TESTS "Build the tests" ON)
if(FRACPIPE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
option(FRACPIPE_BENCH "Build the benchmarks" ON)
if(FRACPIPE_BENCH)
  add_subdirectory(bench)
endif()
