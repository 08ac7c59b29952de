# bench: aerosens_bench, the Google Benchmark program of `make bench` (scripts/bench.sh,
# docs/performance.md). Built with the project (CI builds it) but never registered with CTest.
add_executable(aerosens_bench
  bench_main.cc
  bench_data.cc
  estimator_bench.cc
  sim_bench.cc
  sweep_bench.cc
  ident_bench.cc
  large_study_bench.cc
  machine_bench.cc)
target_link_libraries(aerosens_bench PRIVATE
  aerosens::core aerosens::sweeps aerosens::identification
  benchmark::benchmark
  aerosens_warnings)
target_compile_definitions(aerosens_bench PRIVATE AEROSENS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The machine's yardsticks must not depend on where the linker happens to place them: the FLOP-rate
# loop measured 11.0 instead of 11.8 GFLOP/s when it started 16 bytes past a 64-byte boundary
# (two builds of the same source, docs/performance.md). Loops start on 64-byte boundaries here.
set_source_files_properties(machine_bench.cc PROPERTIES COMPILE_OPTIONS "-falign-loops=64")
# The large-study benchmark runs the aerosens program as a child process (its peak memory alone).
add_dependencies(aerosens_bench aerosens)
target_compile_definitions(aerosens_bench PRIVATE AEROSENS_PROGRAM="$<TARGET_FILE:aerosens>")
