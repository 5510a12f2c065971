add_custom_target(fracpipe_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/src/version.cpp.in
          -DDST=${CMAKE_CURRENT_BINARY_DIR}/version.cpp -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  COMMENT "git commit for the version string")
add_library(common
  src/units.cpp
  src/config.cpp
  src/error.cpp
  src/h5.cpp
  src/log.cpp
  src/summary.cpp
  src/fs.cpp
  src/process.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_dependencies(common fracpipe_version)
target_include_directories(common PUBLIC include)
target_link_libraries(common PUBLIC yaml-cpp Eigen3::Eigen ${HDF5_C_LIBRARIES} spdlog::spdlog
  fmt::fmt nlohmann_json::nlohmann_json)
target_include_directories(common PUBLIC ${HDF5_C_INCLUDE_DIRS})
target_compile_options(common PRIVATE -Wall -Wextra)
