# libFuzzer targets for every parser of untrusted input (configured with -DSOTBENCH_FUZZ=ON and
# clang; scripts/fuzz.sh builds and runs them). Each target links only the parser libraries.
# Seed corpora: tests/fuzz/corpus/<target>/. scripts/fuzz.sh configures the whole build with
# CMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined ...", so the libraries are
# instrumented too; only the fuzz targets link the libFuzzer driver.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SOTBENCH_FUZZ=ON needs clang (configure with CXX=clang++; see scripts/fuzz.sh)")
endif()
function(sotbench_add_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} sotbench_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE SOTBENCH_TEST_DATA="${SOTBENCH_ROOT}/tests/data")
  list(APPEND SOTBENCH_FUZZERS ${name})
  set(SOTBENCH_FUZZERS ${SOTBENCH_FUZZERS} PARENT_SCOPE)
endfunction()

sotbench_add_fuzzer(fuzz_tables fuzz_tables.cpp sotbench_nuscenes)
sotbench_add_fuzzer(fuzz_pcd_bin fuzz_pcd_bin.cpp sotbench_core)
sotbench_add_fuzzer(fuzz_npy_dict fuzz_npy_dict.cpp sotbench_core)
sotbench_add_fuzzer(fuzz_mask_file fuzz_mask_file.cpp sotbench_masks)
sotbench_add_fuzzer(fuzz_rle fuzz_rle.cpp sotbench_masks)
sotbench_add_fuzzer(fuzz_records_jsonl fuzz_records_jsonl.cpp sotbench_contracts)
sotbench_add_fuzzer(fuzz_records_csv fuzz_records_csv.cpp sotbench_contracts)
sotbench_add_fuzzer(fuzz_coco_masks fuzz_coco_masks.cpp sotbench_cues)

add_custom_target(fuzzers DEPENDS ${SOTBENCH_FUZZERS})
