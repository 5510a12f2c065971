fracpipe_stage_tests(flow flow_lib)
