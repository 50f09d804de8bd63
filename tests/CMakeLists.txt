# One GoogleTest executable per concern; CTest runs them all (labels select subsets).
include(GoogleTest)

# hrad_add_test(name lib... [LABELS label...]): every test is labelled `unit`; the parallel
# ones also `parallel` (the ThreadSanitizer run selects them: ctest --preset tsan). CTest
# names are prefixed with the executable ("sweep_cli_test.SweepRun.…"), so that
# `ctest -R sweep` selects a concern's tests.
function(hrad_add_test name)
  cmake_parse_arguments(ARG "" "" "LABELS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_UNPARSED_ARGUMENTS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${name}."
                       PROPERTIES LABELS "unit;${ARG_LABELS}")
endfunction()

# scenes/
hrad_add_test(polygon_test hrad_scenes)
hrad_add_test(json_locator_test hrad_scenes)
hrad_add_test(scene_json_test hrad_scenes)
hrad_add_test(scene_errors_test hrad_scenes)
hrad_add_test(builtin_scenes_test hrad_scenes)
hrad_add_test(load_test hrad_scenes)
hrad_add_test(office_scenes_test hrad_solver)
hrad_add_test(obj_loader_test hrad_scenes)
hrad_add_test(mgf_loader_test hrad_scenes)
hrad_add_test(colour_test hrad_scenes)
hrad_add_test(face_repair_test hrad_scenes)
hrad_add_test(mgf_repair_test hrad_solver)
hrad_add_test(obj_repair_test hrad_solver)

# solver/
hrad_add_test(basis_test hrad_solver)
hrad_add_test(quadrature_test hrad_solver)
hrad_add_test(kernel_test hrad_solver)
hrad_add_test(near_cells_test hrad_solver)
hrad_add_test(patch_grid_test hrad_solver)
hrad_add_test(sorted_list_test hrad_solver)
hrad_add_test(exact_answers_test hrad_solver)
hrad_add_test(reference_form_factor_test hrad_scenes)
hrad_add_test(occluded_answers_test hrad_solver)
hrad_add_test(energy_balance_test hrad_solver)
hrad_add_test(hard_cases_test hrad_solver)
hrad_add_test(solver_invariants_test hrad_solver)

# variants/: linked as objects so every registrar is kept. One CTest test per variant (not
# per case), so that each process solves the sequential references once.
add_executable(variants_test variants_test.cpp)
target_link_libraries(variants_test PRIVATE hrad_variants hrad_solver GTest::gtest
                                            GTest::gtest_main)
foreach(group emitter transfer element)
  add_test(NAME variants_test.${group}
           COMMAND variants_test --gtest_filter=All/EveryVariant.*/${group}_*)
  set_tests_properties(variants_test.${group} PROPERTIES LABELS "unit;parallel")
endforeach()
add_test(NAME variants_test.schedulers
         COMMAND variants_test --gtest_filter=Schedulers/*:SchedulerRegistry.*:Schedulers.*)
set_tests_properties(variants_test.schedulers PROPERTIES LABELS "unit;parallel")
add_test(NAME variants_test.other
         COMMAND variants_test --gtest_filter=-All/EveryVariant.*/emitter_*:All/EveryVariant.*/transfer_*:All/EveryVariant.*/element_*:Schedulers/*:SchedulerRegistry.*:Schedulers.*:Smoke/*)
set_tests_properties(variants_test.other PROPERTIES LABELS "unit;parallel")

# The ThreadSanitizer smoke run (scripts/sanitize, in the README's test command): every
# variant with each of its mechanisms at 2 and 4 threads on the small scenes.
if(HRAD_SANITIZE MATCHES "thread")
  add_test(NAME sanitize.variants_smoke COMMAND variants_test --gtest_filter=Smoke/*:SiblingLinks.*)
  set_tests_properties(sanitize.variants_smoke PROPERTIES LABELS "sanitize"
    ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1 second_deadlock_stack=1")
endif()

# Fuzzing: the targets' bodies, and every seed and crash input replayed in the normal suite.
add_subdirectory(fuzz)
hrad_add_test(fuzz_inputs_test hrad_variants hrad_fuzz_entries)
target_compile_definitions(fuzz_inputs_test PRIVATE HRAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# bench/: probes, and the command line end to end.
hrad_add_test(harness_probe_test hrad_bench)
hrad_add_test(cli_test nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE HRAD_BINARY="$<TARGET_FILE:hrad>")
add_dependencies(cli_test hrad)
hrad_add_test(accuracy_test hrad_bench nlohmann_json::nlohmann_json)
target_compile_definitions(accuracy_test PRIVATE HRAD_BINARY="$<TARGET_FILE:hrad>"
                                                HRAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(accuracy_test hrad)

# bench/: the sweep (plan, summary arithmetic, the command end to end) and its figures.
hrad_add_test(sweep_plan_test hrad_bench hrad_variants)
hrad_add_test(sweep_summary_test hrad_bench hrad_variants)
hrad_add_test(sweep_cli_test nlohmann_json::nlohmann_json)
target_compile_definitions(sweep_cli_test PRIVATE HRAD_BINARY="$<TARGET_FILE:hrad>")
add_dependencies(sweep_cli_test hrad)
hrad_add_test(figures_test nlohmann_json::nlohmann_json)
hrad_add_test(trace_test hrad_bench hrad_variants)
hrad_add_test(task_batches_test hrad_variants nlohmann_json::nlohmann_json)
target_compile_definitions(task_batches_test PRIVATE HRAD_BINARY="$<TARGET_FILE:hrad>")
add_dependencies(task_batches_test hrad)
hrad_add_test(simulate_test hrad_bench)
target_compile_definitions(simulate_test PRIVATE HRAD_BINARY="$<TARGET_FILE:hrad>")
add_dependencies(simulate_test hrad)
target_compile_definitions(trace_test PRIVATE HRAD_BINARY="$<TARGET_FILE:hrad>")
add_dependencies(trace_test hrad)

# bench/: the regression check (its rules, and the command end to end with a slowdown).
hrad_add_test(regression_compare_test hrad_bench hrad_variants)
hrad_add_test(stress_cli_test nlohmann_json::nlohmann_json)
target_compile_definitions(stress_cli_test PRIVATE HRAD_BINARY="$<TARGET_FILE:hrad>")
add_dependencies(stress_cli_test hrad)
hrad_add_test(regression_cli_test nlohmann_json::nlohmann_json)
target_compile_definitions(regression_cli_test PRIVATE HRAD_BINARY="$<TARGET_FILE:hrad>")
add_dependencies(regression_cli_test hrad)

# `hrad sweep --slurm` against a one-node Slurm the test starts on the loopback and stops
# (tests/slurm/local_cluster.sh): needs root, slurm-wlm and munge (scripts/setup).
add_test(NAME slurm_sweep_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_sweep_test.sh $<TARGET_FILE:hrad>)
set_tests_properties(slurm_sweep_test PROPERTIES LABELS "unit;slurm" RUN_SERIAL TRUE TIMEOUT 600)

# The regression check itself (README, "Regression tracking"): the fixed set against the
# committed baseline. Labelled `regression` and run alone: scripts/test runs it after every
# other test (`ctest -LE regression`, then `ctest -L regression`); its report is printed and
# written to build/<preset>/regress/report.md.
add_test(NAME regression_check
         COMMAND hrad regress ${PROJECT_SOURCE_DIR}/bench/regression/cases.json
                 --out ${CMAKE_BINARY_DIR}/regress
                 --baseline ${PROJECT_SOURCE_DIR}/results/baseline/regression.json)
set_tests_properties(regression_check PROPERTIES LABELS regression RUN_SERIAL TRUE TIMEOUT 1200)
target_compile_definitions(figures_test PRIVATE HRAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
