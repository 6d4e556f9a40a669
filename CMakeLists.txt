# surge: hydraulic transients (water hammer) in pipe networks.
cmake_minimum_required(VERSION 3.25)
project(surge VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SURGE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SURGE_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" ON)
option(SURGE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SURGE_VECTOR_CLONES "Compile the hot loops also for AVX2 and AVX-512, chosen at load time (bitwise-identical results; the MOC interior has its versions on x86-64 either way)" ON)
option(SURGE_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only; scripts/fuzz.sh)" OFF)
# A statically linked `surge` starts in ~3 ms instead of ~25 ms: Debian's shared HDF5 pulls in libcurl and
# some 35 libraries behind it (TLS, Kerberos, LDAP) that the dynamic loader must map and relocate at
# every start, although surge never opens a remote file (docs/performance.md).
option(SURGE_STATIC_DEPENDENCIES "Link HDF5, yaml-cpp and the C++ runtime into the surge executable statically" ON)

# Dependencies: Debian 12 packages only, nothing is downloaded.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
if(SURGE_STATIC_DEPENDENCIES)
  set(HDF5_USE_STATIC_LIBRARIES ON)
endif()
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
include(cmake/StaticDependencies.cmake)
find_package(Threads REQUIRED)

# Warnings on the project's own targets only; no FMA contraction so results do not
# depend on whether the compiler fuses multiply-adds (determinism across builds).
add_library(surge_options INTERFACE)
target_compile_options(surge_options INTERFACE -Wall -Wextra -Wpedantic -ffp-contract=off)
if(SURGE_SANITIZE)
  target_compile_options(surge_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(surge_options INTERFACE -fsanitize=address,undefined)
endif()
if(SURGE_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SURGE_BUILD_FUZZERS needs clang (libFuzzer): configure with CXX=clang++ CC=clang")
  endif()
  # Coverage instrumentation for the library, so the fuzzer is guided through the loader's branches.
  target_compile_options(surge_options INTERFACE -fsanitize=fuzzer-no-link)
endif()

add_library(surge
  src/io/diagnostics.cpp
  src/io/yaml_loader.cpp
  src/io/yaml_tree.cpp
  src/io/results_writer.cpp
  src/io/file_thread.cpp
  src/io/storage_exchange.cpp
  src/io/results_file.cpp
  src/io/summary_writer.cpp
  src/model/network_definition.cpp
  src/model/validate.cpp
  src/discretize/time_step_plan.cpp
  src/friction/swamee.cpp
  src/friction/weighting.cpp
  src/friction/friction_factor_table.cpp
  src/friction/unsteady_friction.cpp
  src/friction/pipe_friction.cpp
  src/friction/direct_convolution.cpp
  src/steady/steady_state.cpp
  src/node/valve_maneuver.cpp
  src/segment/envelope.cpp
  src/segment/moc_interior_kernel.cpp
  src/util/instruction_set.cpp
  src/segment/moc_segment.cpp
  src/segment/moc_interpolating_segment.cpp
  src/segment/sph_kernel.cpp
  src/segment/sph_momentum_interior.cpp
  src/segment/sph_segment.cpp
  src/segment/sph_settings.cpp
  src/simulation/simulation.cpp
  src/simulation/recorder.cpp
  src/simulation/mass_balance.cpp
  src/simulation/state_scan.cpp
  src/simulation/thread_pool.cpp
  src/simulation/work_partition.cpp
  src/study/time_series.cpp
  src/study/error_metrics.cpp
  src/study/reference_csv.cpp
  src/study/exact_reference.cpp
  src/study/probe_target.cpp
  src/study/child_run.cpp
  src/study/study_plan.cpp
  src/study/convergence_order.cpp
  src/study/study_runner.cpp
  src/study/study_output.cpp
  src/study/solver_comparison.cpp
  src/study/comparison_output.cpp
  src/study/plot_script.cpp
  src/regress/golden_table.cpp
  src/regress/golden_file.cpp
  src/regress/golden_comparison.cpp
)
add_library(surge::surge ALIAS surge)
# Where `surge study` / `surge compare` find scripts/plot_study.py (SURGE_SCRIPTS_DIR overrides it).
set_source_files_properties(src/study/plot_script.cpp PROPERTIES
  COMPILE_DEFINITIONS SURGE_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
target_include_directories(surge PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(surge PUBLIC SURGE_VERSION="${PROJECT_VERSION}")
if(SURGE_VECTOR_CLONES)
  target_compile_definitions(surge PRIVATE SURGE_VECTOR_CLONES)
endif()
target_link_libraries(surge
  PUBLIC Eigen3::Eigen
  PRIVATE surge_options surge::yaml_cpp surge::libyaml nlohmann_json::nlohmann_json surge::hdf5 Threads::Threads)

add_executable(surge_cli src/cli/main.cpp src/cli/progress.cpp src/cli/study_commands.cpp
  src/cli/regress_command.cpp)
set_target_properties(surge_cli PROPERTIES OUTPUT_NAME surge)
target_include_directories(surge_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(surge_cli PRIVATE surge::surge surge_options CLI11::CLI11 nlohmann_json::nlohmann_json)
if(SURGE_STATIC_DEPENDENCIES AND NOT SURGE_SANITIZE)
  # The C++ runtime too: its ~2000 symbol relocations are most of what the loader still does at start.
  target_link_options(surge_cli PRIVATE -static-libstdc++ -static-libgcc)
endif()

if(SURGE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SURGE_BUILD_FUZZERS)
  add_executable(surge_yaml_loader_fuzzer fuzz/yaml_loader_fuzzer.cpp)
  target_link_libraries(surge_yaml_loader_fuzzer PRIVATE surge::surge surge_options)
  target_link_options(surge_yaml_loader_fuzzer PRIVATE -fsanitize=fuzzer)
endif()
if(SURGE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
