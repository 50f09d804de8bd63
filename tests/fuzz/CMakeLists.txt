# What each fuzz target does with an input (fuzz_entries.h): linked by the libFuzzer
# targets and by tests/fuzz_inputs_test, which replays the seeds and every crash found.
add_library(hrad_fuzz_entries STATIC fuzz_entries.cpp)
# The sweep config checks variant names: each executable links the variants (an OBJECT
# library) itself, as every hrad executable does.
target_link_libraries(hrad_fuzz_entries PUBLIC hrad_bench)

if(HRAD_FUZZ)
  # libFuzzer targets (the `fuzz` preset: clang, -fsanitize=fuzzer,address,undefined), one per
  # reader of user input; scripts/fuzz TARGET SECONDS runs one on its seed corpus.
  foreach(target scene_json obj mgf scene_parameters sweep_config)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE hrad_variants hrad_fuzz_entries)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
