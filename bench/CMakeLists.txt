# Google Benchmark programs: ns per node-step of the kernels and whole-run times (docs/performance.md).
add_executable(surge_benchmarks moc_benchmark.cpp convolution_benchmark.cpp sph_benchmark.cpp node_benchmark.cpp
  output_benchmark.cpp
  bare_moc_kernel_benchmark.cpp core_clock_benchmark.cpp network_benchmark.cpp)
# The bare kernel gets every instruction of the machine it is built on, as the bare loop below does.
set_source_files_properties(bare_moc_kernel_benchmark.cpp PROPERTIES COMPILE_OPTIONS -march=native)
target_include_directories(surge_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(surge_benchmarks PRIVATE SURGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(surge_benchmarks PRIVATE surge::surge surge_options benchmark::benchmark benchmark::benchmark_main)

# The bare hand-written MOC loop of the reference rig: the yardstick for `surge run` (scripts/benchmarks.sh).
add_executable(surge_bare_moc_loop bare_moc_loop.cpp)
target_compile_options(surge_bare_moc_loop PRIVATE -march=native)
