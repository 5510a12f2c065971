# Benchmarks (docs/benchmarks.md). Plain timed executables: each measurement is one long run.
foreach(b bench_genesis bench_mechanics bench_sneddon)
  add_executable(${b} ${b}.cpp)
  target_link_libraries(${b} PRIVATE fracsim_lib)
  target_compile_options(${b} PRIVATE -Wall -Wextra)
endforeach()

# Forward models and mapping (issue 4): the built-in, OpenFOAM and OPM runners of flow_lib
# and the zigzag mapping of mapper_lib.
if(TARGET mapper_lib)
  foreach(b bench_forward bench_mapping)
    add_executable(${b} ${b}.cpp)
    target_link_libraries(${b} PRIVATE flow_lib mapper_lib)
    target_compile_options(${b} PRIVATE -Wall -Wextra)
  endforeach()
endif()

# KGD accuracy vs cost of the coupling knobs (issue 3).
add_executable(bench_kgd bench_kgd.cpp)
target_link_libraries(bench_kgd PRIVATE fracsim_lib)
target_compile_options(bench_kgd PRIVATE -Wall -Wextra)
target_compile_definitions(bench_kgd PRIVATE FRACPIPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
