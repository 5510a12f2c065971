# Benchmarks (docs/benchmarks.md). Plain timed executables: each measurement is one long run.
foreach(b bench_genesis bench_mechanics bench_sneddon)
  add_executable(${b} ${b}.cpp)
  target_link_libraries(${b} PRIVATE fracsim_lib)
  target_compile_options(${b} PRIVATE -Wall -Wextra)
endforeach()
