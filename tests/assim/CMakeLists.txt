fracpipe_stage_tests(assim assim_lib)
# fracpipe_test passes LABELS "${T_LABELS}" inside gtest_discover_tests' PROPERTIES, where
# the list splits and only the first label survives (measured: ctest -N -L slow lists
# nothing). Until tests/CMakeLists.txt is fixed, label the slow test here: this file is
# included after the discovered tests.
# Guarded by the file gtest_discover_tests writes once the executable is built (before
# that the test is a *_NOT_BUILT placeholder and setting its properties would be an error).
set(_slow_tests "${CMAKE_CURRENT_BINARY_DIR}/assim_validation_ch7_full_slow[1]_tests.cmake")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/assim_slow_labels.cmake
  "if(EXISTS \"${_slow_tests}\")\n"
  "  set_tests_properties(assim_validation_ch7_full_slow.Ch7ValidationFull.AccurateKnowledge"
  " PROPERTIES LABELS \"validation;slow\")\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  ${CMAKE_CURRENT_BINARY_DIR}/assim_slow_labels.cmake)
