fracpipe_stage_tests(workflows workflows_lib)
# The integration tests run the real executables of this build.
if(TARGET workflows_integration_workflow)
  foreach(exe workflow fracsim mapper assim fracpipeDarcyFoam)
    if(TARGET ${exe})
      add_dependencies(workflows_integration_workflow ${exe})
    endif()
  endforeach()
endif()
