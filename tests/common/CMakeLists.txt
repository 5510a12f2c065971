fracpipe_stage_tests(common common)
