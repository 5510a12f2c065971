# OPM Flow summary reader (DESIGN 5): opm-common's Opm::EclIO::ESmry from Debian's
# libopm-common-dev, found through its pkg-config file. The runner needs `flow`
# (libopm-simulators-bin) only at run time.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OPM_COMMON IMPORTED_TARGET opm-common)
if(NOT OPM_COMMON_FOUND)
  message(FATAL_ERROR "opm-common not found: install Debian's libopm-common-dev (./setup.sh does)")
endif()
target_link_libraries(flow_lib PRIVATE PkgConfig::OPM_COMMON)
