fracpipe_stage_tests(workflows workflows_lib)
# The integration tests run the real executables of this build.
if(TARGET workflows_integration_workflow)
  foreach(exe workflow fracsim mapper assim fracpipeDarcyFoam)
    if(TARGET ${exe})
      add_dependencies(workflows_integration_workflow ${exe})
    endif()
  endforeach()
endif()

# README.md followed literally in a fresh clone: `./setup.sh && build/workflows/workflow run
# ...` (setup.sh builds the pipeline from scratch there), then its figures. Measured: PASS in
# 24 min 45 s (145 build steps and the quickstart; 2 cores, load average ~7, niced). A script test with the slow label (left out by `ctest -LE slow`); exit 77 is
# a skip (a Debian package of setup.sh missing: the test never installs packages).
add_test(NAME workflows_readme_fresh_clone_slow
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readme_fresh_clone.sh ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/test-tmp/workflows/readme_fresh_clone)
set_tests_properties(workflows_readme_fresh_clone_slow PROPERTIES
  LABELS integration_slow TIMEOUT 5400 SKIP_RETURN_CODE 77)
