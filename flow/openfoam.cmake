# fracpipeDarcyFoam, the project's OpenFOAM solver (DESIGN 5 and 8), built against the
# installed Debian openfoam v1912 with the headers that flow/openfoam/fetch_headers.sh
# unpacked from Debian's source package into a cache outside the checkout. Without that
# cache the solver is skipped (the runner then reports "not built").
set(_foam_default "$ENV{XDG_CACHE_HOME}")
if(NOT _foam_default)
  set(_foam_default "$ENV{HOME}/.cache")
endif()
set(_foam_default "${_foam_default}/fracpipe/openfoam-src")
if(DEFINED ENV{FRACPIPE_OPENFOAM_SRC} AND NOT "$ENV{FRACPIPE_OPENFOAM_SRC}" STREQUAL "")
  set(_foam_default "$ENV{FRACPIPE_OPENFOAM_SRC}")
endif()
set(FRACPIPE_OPENFOAM_SRC "${_foam_default}" CACHE PATH
  "Cache made by flow/openfoam/fetch_headers.sh (OpenFOAM v1912 source with lnInclude)")
set(_foam_src "${FRACPIPE_OPENFOAM_SRC}/tree/src")
set(_foam_libs OpenFOAM OSspecific/POSIX finiteVolume meshTools fvOptions sampling)
set(_foam_ok TRUE)
foreach(lib ${_foam_libs})
  if(NOT IS_DIRECTORY "${_foam_src}/${lib}/lnInclude")
    set(_foam_ok FALSE)
  endif()
endforeach()
if(NOT EXISTS "${FRACPIPE_OPENFOAM_SRC}/.complete")
  set(_foam_ok FALSE)
endif()

# Link directory of the installed libraries, from the package's own file list.
execute_process(COMMAND dpkg -L libopenfoam OUTPUT_VARIABLE _foam_files ERROR_QUIET)
string(REGEX MATCH "[^\n]*/libfiniteVolume\\.so" _foam_fv "${_foam_files}")
if(NOT _foam_fv)
  execute_process(COMMAND dpkg -L openfoam OUTPUT_VARIABLE _foam_files ERROR_QUIET)
  string(REGEX MATCH "[^\n]*/libfiniteVolume\\.so" _foam_fv "${_foam_files}")
endif()

if(NOT _foam_ok OR NOT _foam_fv)
  message(STATUS "fracpipeDarcyFoam: skipped (headers in ${FRACPIPE_OPENFOAM_SRC}: ${_foam_ok}; "
    "libfiniteVolume.so: '${_foam_fv}'); run flow/openfoam/fetch_headers.sh and install "
    "Debian's openfoam (setup.sh does both)")
  return()
endif()
get_filename_component(_foam_libdir "${_foam_fv}" DIRECTORY)
message(STATUS "fracpipeDarcyFoam: headers ${_foam_src}, libraries ${_foam_libdir}")

file(GLOB _foam_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/openfoam/solver/*.C)
add_executable(fracpipeDarcyFoam ${_foam_sources})
set_source_files_properties(${_foam_sources} PROPERTIES LANGUAGE CXX)
# OpenFOAM v1912's own flags (wmake rules linux64Gcc, DESIGN 8); its headers are C++11
# and not -Wall -Wextra clean, so they are system includes and the project flags stay off.
set_target_properties(fracpipeDarcyFoam PROPERTIES CXX_STANDARD 11 CXX_EXTENSIONS OFF
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_compile_options(fracpipeDarcyFoam PRIVATE -m64 -ftemplate-depth-100 -fPIC
  -Wno-deprecated-copy -Wno-class-memaccess)
target_compile_definitions(fracpipeDarcyFoam PRIVATE OPENFOAM=1912 WM_DP WM_LABEL_SIZE=32
  NoRepository)
target_include_directories(fracpipeDarcyFoam SYSTEM PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/openfoam/solver
  ${_foam_src}/finiteVolume/lnInclude ${_foam_src}/meshTools/lnInclude
  ${_foam_src}/fvOptions/lnInclude ${_foam_src}/sampling/lnInclude
  ${_foam_src}/OpenFOAM/lnInclude ${_foam_src}/OSspecific/POSIX/lnInclude)
target_link_directories(fracpipeDarcyFoam PRIVATE ${_foam_libdir})
target_link_libraries(fracpipeDarcyFoam PRIVATE -Wl,--no-as-needed finiteVolume fvOptions
  meshTools OpenFOAM Pstream dl m)
# The runner finds the solver this build made (FRACPIPE_DARCYFOAM overrides at run time).
target_compile_definitions(flow_lib PRIVATE
  FRACPIPE_DARCYFOAM_PATH="$<TARGET_FILE:fracpipeDarcyFoam>")
add_dependencies(flow_lib fracpipeDarcyFoam)
