configure_file(src/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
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
target_include_directories(common PUBLIC include)
target_link_libraries(common PUBLIC yaml-cpp Eigen3::Eigen ${HDF5_C_LIBRARIES} spdlog::spdlog
  fmt::fmt nlohmann_json::nlohmann_json)
target_include_directories(common PUBLIC ${HDF5_C_INCLUDE_DIRS})
target_compile_options(common PRIVATE -Wall -Wextra)
