include(GoogleTest)

# One GoogleTest program per area: tests/<area>/*_test.cpp, linked to that area's library and the
# libraries before it. The CLI suites, tests/<area>/cli_*_test.cpp, run the `sotbench` program:
# they are a separate program per area (<area>_cli_tests), the only tests that need the program
# built. Test data lives in tests/data; tests find it through SOTBENCH_TEST_DATA.
function(sotbench_area_tests area)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*_test.cpp)
  file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/cli_*_test.cpp)
  if(cli_sources)
    list(REMOVE_ITEM sources ${cli_sources})
  endif()
  foreach(kind unit cli)
    if(kind STREQUAL "unit")
      set(target ${area}_tests)
      set(files ${sources})
    else()
      set(target ${area}_cli_tests)
      set(files ${cli_sources})
    endif()
    if(NOT files)
      continue()
    endif()
    add_executable(${target} ${files})
    target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main GTest::gmock sotbench_warnings)
    target_compile_definitions(${target} PRIVATE
      SOTBENCH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
      SOTBENCH_CONFIGS="${SOTBENCH_ROOT}/configs")
    if(kind STREQUAL "cli")
      target_compile_definitions(${target} PRIVATE SOTBENCH_BINARY="$<TARGET_FILE:sotbench>")
      add_dependencies(${target} sotbench)
    endif()
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${area})
  endforeach()
endfunction()

sotbench_area_tests(core sotbench_core)
sotbench_area_tests(masks sotbench_masks)
sotbench_area_tests(nuscenes sotbench_nuscenes)
sotbench_area_tests(synth sotbench_synth)
sotbench_area_tests(eval sotbench_eval)

# Google Benchmark programs: tests/benchmarks/bench_*.cpp, one program each (not run by ctest).
function(sotbench_benchmark name)
  add_executable(${name} benchmarks/${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} benchmark::benchmark sotbench_warnings)
endfunction()
if(SOTBENCH_BENCHMARKS)
  sotbench_benchmark(bench_tables sotbench_nuscenes)
  sotbench_benchmark(bench_camera sotbench_synth)
  sotbench_benchmark(bench_generator sotbench_synth)
  sotbench_benchmark(bench_overlap sotbench_eval)
  sotbench_benchmark(bench_eval sotbench_eval)
endif()
