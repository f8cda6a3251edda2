include(GoogleTest)

# One GoogleTest program per area: tests/<area>/*_test.cpp, linked to that area's library.
# Test data lives in tests/data; tests find it through SOTBENCH_TEST_DATA.
function(sotbench_area_tests area)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${area}_tests ${sources})
  target_link_libraries(${area}_tests PRIVATE ${ARGN} GTest::gtest GTest::gtest_main GTest::gmock sotbench_warnings)
  target_compile_definitions(${area}_tests PRIVATE
    SOTBENCH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    SOTBENCH_CONFIGS="${SOTBENCH_ROOT}/configs"
    SOTBENCH_BINARY="$<TARGET_FILE:sotbench>")
  add_dependencies(${area}_tests sotbench)
  gtest_discover_tests(${area}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${area})
endfunction()

sotbench_area_tests(core sotbench_core nlohmann_json::nlohmann_json)
if(TARGET sotbench_nuscenes)
  sotbench_area_tests(nuscenes sotbench_nuscenes)
endif()
if(TARGET sotbench_eval)
  sotbench_area_tests(eval sotbench_eval sotbench_nuscenes)
endif()
if(TARGET sotbench_masks)
  sotbench_area_tests(masks sotbench_masks)
endif()
if(TARGET sotbench_synth)
  sotbench_area_tests(synth sotbench_synth sotbench_masks sotbench_nuscenes)
endif()

# The bad-input catalogue (tests/cli): runs the sotbench binary on a generated tiny dataset (made
# once by the fixture test cli_tiny_dataset) and on tests/data/handmade.
if(TARGET sotbench_synth)
  set(SOTBENCH_TINY_DATASET ${CMAKE_CURRENT_BINARY_DIR}/tiny-seed1)
  add_test(NAME cli_tiny_dataset
           COMMAND sotbench generate --preset tiny --seed 1 --no-images --replace --out ${SOTBENCH_TINY_DATASET})
  set_tests_properties(cli_tiny_dataset PROPERTIES FIXTURES_SETUP tiny_dataset LABELS cli)
  file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
  add_executable(cli_tests ${cli_sources})
  target_link_libraries(cli_tests PRIVATE sotbench_nuscenes GTest::gtest GTest::gtest_main sotbench_warnings)
  target_compile_definitions(cli_tests PRIVATE
    SOTBENCH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    SOTBENCH_TINY_DATASET="${SOTBENCH_TINY_DATASET}"
    SOTBENCH_BINARY="$<TARGET_FILE:sotbench>")
  add_dependencies(cli_tests sotbench)
  gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli FIXTURES_REQUIRED tiny_dataset)
endif()

# Google Benchmark programs: tests/benchmarks/bench_*.cpp, one program each (not run by ctest).
if(SOTBENCH_BENCHMARKS)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/bench_*.cpp)
  foreach(src ${bench_sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE sotbench_core benchmark::benchmark sotbench_warnings)
    foreach(lib sotbench_nuscenes sotbench_eval sotbench_masks sotbench_synth)
      if(TARGET ${lib})
        target_link_libraries(${name} PRIVATE ${lib})
      endif()
    endforeach()
  endforeach()
endif()
