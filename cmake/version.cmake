# Writes DST from SRC with FRACPIPE_VERSION = PROJECT_VERSION + the git commit of SOURCE_DIR
# at build time (not configure time), so every output names the commit it was built from.
# configure_file leaves DST untouched when the text is unchanged: nothing recompiles then.
execute_process(COMMAND git describe --always --dirty --abbrev=12
  WORKING_DIRECTORY ${SOURCE_DIR}
  OUTPUT_VARIABLE FRACPIPE_GIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT FRACPIPE_GIT)
  set(FRACPIPE_GIT "unknown")
endif()
set(FRACPIPE_VERSION "${PROJECT_VERSION}+${FRACPIPE_GIT}")
configure_file(${SRC} ${DST} @ONLY)
