include(GoogleTest)

# Generated datasets shared by the test programs, made once per ctest run as CTest fixtures (a
# test that needs one lists it in FIXTURES; ctest runs the setup first, also under -R):
#   tiny_dataset: `sotbench generate --preset tiny --seed 3` in SOTBENCH_TINY_ROOT (~12 s on 2 cores).
set(SOTBENCH_TINY_ROOT ${CMAKE_CURRENT_BINARY_DIR}/fixtures/tiny)
add_test(NAME fixture.tiny_dataset.generate
         COMMAND ${CMAKE_COMMAND} -DBIN=$<TARGET_FILE:sotbench> -DOUT=${SOTBENCH_TINY_ROOT}
                 "-DARGS=--preset;tiny;--seed;3;--threads;2" -P ${CMAKE_CURRENT_SOURCE_DIR}/support/generate_fixture.cmake)
add_test(NAME fixture.tiny_dataset.remove COMMAND ${CMAKE_COMMAND} -E rm -rf ${SOTBENCH_TINY_ROOT})
set_tests_properties(fixture.tiny_dataset.generate PROPERTIES FIXTURES_SETUP tiny_dataset)
set_tests_properties(fixture.tiny_dataset.remove PROPERTIES FIXTURES_CLEANUP tiny_dataset)

# One GoogleTest program per area: tests/<area>/*_test.cpp, linked to that area's library.
# Test data lives in tests/data; tests find it through SOTBENCH_TEST_DATA.
# sotbench_area_tests(area libraries... [FIXTURES fixture...])
function(sotbench_area_tests area)
  cmake_parse_arguments(ARG "" "" "FIXTURES" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${area}_tests ${sources})
  target_link_libraries(${area}_tests PRIVATE ${ARG_UNPARSED_ARGUMENTS} GTest::gtest GTest::gtest_main GTest::gmock sotbench_warnings)
  target_compile_definitions(${area}_tests PRIVATE
    SOTBENCH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    SOTBENCH_CONFIGS="${SOTBENCH_ROOT}/configs"
    SOTBENCH_TINY_ROOT="${SOTBENCH_TINY_ROOT}"
    SOTBENCH_BINARY="$<TARGET_FILE:sotbench>")
  add_dependencies(${area}_tests sotbench)
  set(properties LABELS ${area})
  if(ARG_FIXTURES)
    list(APPEND properties FIXTURES_REQUIRED "${ARG_FIXTURES}")
  endif()
  gtest_discover_tests(${area}_tests DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
endfunction()

sotbench_area_tests(core sotbench_core nlohmann_json::nlohmann_json)
sotbench_area_tests(contracts sotbench_contracts)
if(TARGET sotbench_nuscenes)
  sotbench_area_tests(nuscenes sotbench_nuscenes sotbench_contracts)
endif()
if(TARGET sotbench_eval)
  sotbench_area_tests(eval sotbench_eval sotbench_nuscenes FIXTURES tiny_dataset)
endif()
if(TARGET sotbench_masks)
  sotbench_area_tests(masks sotbench_masks)
endif()
if(TARGET sotbench_cues)
  sotbench_area_tests(cues sotbench_cues sotbench_nuscenes sotbench_synth TBB::tbb FIXTURES tiny_dataset)
endif()
if(TARGET sotbench_synth)
  sotbench_area_tests(synth sotbench_synth sotbench_masks sotbench_nuscenes FIXTURES tiny_dataset)
endif()

# Google Benchmark programs: tests/benchmarks/bench_*.cpp, one program each (not run by ctest).
if(SOTBENCH_BENCHMARKS)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/bench_*.cpp)
  foreach(src ${bench_sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE sotbench_core benchmark::benchmark sotbench_warnings)
    target_compile_definitions(${name} PRIVATE SOTBENCH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
    foreach(lib sotbench_nuscenes sotbench_eval sotbench_masks sotbench_synth sotbench_cues)
      if(TARGET ${lib})
        target_link_libraries(${name} PRIVATE ${lib})
      endif()
    endforeach()
  endforeach()
endif()
