# Forward models (DESIGN 5): built-in Darcy solver, OpenFOAM and OPM Flow runners.
file(GLOB FLOW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(NOT FLOW_SOURCES)
  return()  # nothing written yet
endif()
add_library(flow_lib ${FLOW_SOURCES})
target_include_directories(flow_lib PUBLIC include)
target_link_libraries(flow_lib PUBLIC common CHOLMOD::CHOLMOD Eigen3::Eigen)
target_compile_options(flow_lib PRIVATE -Wall -Wextra)
# Optional parts (OpenFOAM solver, OPM reader) add themselves here.
file(GLOB FLOW_EXTRAS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(extra ${FLOW_EXTRAS})
  include(${extra})
endforeach()
