fracpipe_stage_tests(assim assim_lib)
