# The `hrad` executable and its probes; the Google Benchmark suites.
add_library(hrad_bench STATIC
  accuracy_command.cpp
  accuracy_error.cpp
  answer_deviation.cpp
  cachegrind.cpp
  calibration.cpp
  child_process.cpp
  harness_probe.cpp
  machine_load.cpp
  memory_budget.cpp
  mesh_export.cpp
  output_file.cpp
  papi_counters.cpp
  regression_cases.cpp
  regression_command.cpp
  regression_compare.cpp
  regression_measure.cpp
  stress_command.cpp
  result_json.cpp
  sim_calibration.cpp
  sim_engine.cpp
  sim_trace.cpp
  sim_workload.cpp
  simulate.cpp
  simulate_command.cpp
  time_account_report.cpp
  trace_file.cpp
  slurm_jobs.cpp
  sweep_command.cpp
  sweep_config.cpp
  sweep_plan.cpp
  sweep_progress.cpp
  sweep_runner.cpp
  sweep_slurm.cpp
  sweep_store.cpp
  sweep_summary.cpp
  topology.cpp
)
# The variants (an OBJECT library) are linked into each executable directly, so every
# registrar object is kept.
target_link_libraries(hrad_bench PUBLIC hrad_solver nlohmann_json::nlohmann_json CLI11::CLI11
                      PkgConfig::HWLOC PkgConfig::PAPI)
target_include_directories(hrad_bench SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_compile_definitions(hrad_bench PUBLIC HRAD_VERSION="${PROJECT_VERSION}")

add_executable(hrad main.cpp)
target_link_libraries(hrad PRIVATE hrad_variants hrad_bench CLI11::CLI11)

# Google Benchmark suites: `build/release/bench/hrad_micro --benchmark_format=json`.
if(HRAD_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(hrad_micro
    micro/kernel_bench.cpp
    micro/push_pull_bench.cpp
    micro/solve_bench.cpp
    micro/visibility_bench.cpp
  )
  target_link_libraries(hrad_micro PRIVATE hrad_solver benchmark::benchmark benchmark::benchmark_main)
endif()
