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

# Slow tests: end-to-end tests that take seconds and only re-run, through the `sotbench` program or
# a child process, code that unit tests already cover. Their label is `<area>-slow` (one label:
# gtest_discover_tests flattens a list of labels), so `ctest -LE slow` skips them (-L and -LE take
# regular expressions) and `ctest -L <area>` still runs them. The sanitizer stage of CI skips them
# (tests/README.md lists why each is here); every other run includes them.
set(SOTBENCH_SLOW_TESTS
  "CliTrackCache.*"                                    # track cache via the CLI: runner/track_cache_test.cpp
  "CliRun.ShardsMergedAreTheSingleRun"                 # whole-run byte identity: shards, resume, threads,
  "CliRun.ResumeAfterSigkillGivesTheSameBytes"         #   caches, --masks (the runner and cache units
  "CliRun.TwoThreadsGiveTheSameBytes"                  #   run under the sanitizers; CliRun.Writes... and
  "CliRun.CueCacheColdAndWarmGiveTheSameBytes"         #   CliRun.AFailingTracklet... stay)
  "CliRun.MasksOptionReplacesTheMaskFilesOfTheCueVariants"
  "CliRun.MasksOptionOverAMaskSetReadsTheSourceResizedToTheSetsSize"
  "CliCues.CacheAndCocoSourceGiveTheSameSummary"       # cues/cache_test.cpp, mask_sources_test.cpp
  "CliStats.BinsAgreeWithCuesAndDoNotDependOnThreads"  # cues/point_stats_test.cpp
  "CliRenderTracklets.*"                               # eval/tracklet_picture_test.cpp
  "RealFrameCues.RenderCuesWritesTheImages"            # the real frame's cues: real_frame_cues_test.cpp
  "Outputs.GenerateInterruptedKeepsThePreviousDatasetWhole"  # a kill timed against generate: core StagedFolder
  "RunFaults.*KilledAtRandomPoints*"                   # SIGKILLs of run, merge, train + resume: atomic files, parts
  "Reproduce.*"                                        # scripts/reproduce.sh end to end
  "Registry/EveryTracker.*/external"                   # a Python child per tracklet: External.*, Faults/*
  "TorchClient.*")                                     # the PyTorch example client (python3-torch)
list(JOIN SOTBENCH_SLOW_TESTS ":" SOTBENCH_SLOW_FILTER)

# Registers a GoogleTest program's tests with ctest, labelled `label`, the slow ones `label-slow`.
function(sotbench_discover target label)
  cmake_parse_arguments(ARG "" "" "PROPERTIES" ${ARGN})
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${SOTBENCH_SLOW_FILTER}"
                       PROPERTIES LABELS "${label}" ${ARG_PROPERTIES})
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 TEST_FILTER "${SOTBENCH_SLOW_FILTER}"
                       PROPERTIES LABELS "${label}-slow" ${ARG_PROPERTIES})
endfunction()

# One GoogleTest program per area: tests/<area>/*_test.cpp, linked to that area's library and the
# libraries before it. The CLI suites, tests/<area>/cli_*_test.cpp, run the `sotbench` program:
# they are a separate program per area (<area>_cli_tests), the only tests that need the program
# built. Test data lives in tests/data; tests find it through SOTBENCH_TEST_DATA.
# sotbench_area_tests(area libraries... [FIXTURES fixture...])
function(sotbench_area_tests area)
  cmake_parse_arguments(ARG "" "" "FIXTURES" ${ARGN})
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
    target_link_libraries(${target} PRIVATE ${ARG_UNPARSED_ARGUMENTS} GTest::gtest GTest::gtest_main GTest::gmock sotbench_warnings)
    target_compile_definitions(${target} PRIVATE
      SOTBENCH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
      SOTBENCH_CONFIGS="${SOTBENCH_ROOT}/configs"
      SOTBENCH_TINY_ROOT="${SOTBENCH_TINY_ROOT}")
    if(TARGET sotbench_learned)
      add_dependencies(${target} sotbench_learned)  # loaded at run time (src/core/modules.hpp)
    endif()
    if(kind STREQUAL "cli")
      target_compile_definitions(${target} PRIVATE SOTBENCH_BINARY="$<TARGET_FILE:sotbench>")
      add_dependencies(${target} sotbench)
    endif()
    set(properties "")
    if(ARG_FIXTURES)
      list(APPEND properties FIXTURES_REQUIRED "${ARG_FIXTURES}")
    endif()
    sotbench_discover(${target} ${area} PROPERTIES ${properties})
  endforeach()
endfunction()

sotbench_area_tests(core sotbench_core)
sotbench_area_tests(contracts sotbench_contracts)
sotbench_area_tests(masks sotbench_masks)
sotbench_area_tests(nuscenes sotbench_nuscenes sotbench_contracts)
sotbench_area_tests(synth sotbench_synth FIXTURES tiny_dataset)
sotbench_area_tests(cues sotbench_cues sotbench_nuscenes sotbench_synth TBB::tbb FIXTURES tiny_dataset)
sotbench_area_tests(eval sotbench_eval sotbench_nuscenes FIXTURES tiny_dataset)
sotbench_area_tests(trackers sotbench_trackers sotbench_runner sotbench_cues sotbench_nuscenes sotbench_eval TBB::tbb FIXTURES tiny_dataset)
target_compile_definitions(trackers_tests PRIVATE SOTBENCH_SOURCE_ROOT="${SOTBENCH_ROOT}")
sotbench_area_tests(runner sotbench_runner sotbench_eval sotbench_nuscenes FIXTURES tiny_dataset)
# The learned trackers (libtorch): only in builds that have it (SOTBENCH_HAVE_TORCH).
if(SOTBENCH_HAVE_TORCH)
  sotbench_area_tests(learned sotbench_trackers sotbench_runner sotbench_nuscenes FIXTURES tiny_dataset)
  sotbench_area_tests(training sotbench_training sotbench_runner FIXTURES tiny_dataset)
endif()

# The bad-input catalogue (tests/cli): runs the sotbench binary on a generated tiny dataset (made
# once by the fixture test cli_tiny_dataset) and on tests/data/handmade.
set(SOTBENCH_TINY_DATASET ${CMAKE_CURRENT_BINARY_DIR}/tiny-seed1)
add_test(NAME cli_tiny_dataset
         COMMAND sotbench generate --preset tiny --seed 1 --no-images --replace --out ${SOTBENCH_TINY_DATASET})
set_tests_properties(cli_tiny_dataset PROPERTIES FIXTURES_SETUP cli_tiny_dataset LABELS cli)
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(cli_tests ${cli_sources})
target_link_libraries(cli_tests PRIVATE sotbench_nuscenes GTest::gtest GTest::gtest_main sotbench_warnings)
target_compile_definitions(cli_tests PRIVATE
  SOTBENCH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SOTBENCH_TINY_DATASET="${SOTBENCH_TINY_DATASET}"
  SOTBENCH_BINARY="$<TARGET_FILE:sotbench>")
target_compile_definitions(cli_tests PRIVATE SOTBENCH_HAVE_TORCH=$<BOOL:${SOTBENCH_HAVE_TORCH}>)
add_dependencies(cli_tests sotbench)
sotbench_discover(cli_tests cli PROPERTIES FIXTURES_REQUIRED cli_tiny_dataset)

# The Slurm test (tests/slurm/slurm_test.sh): `sotbench slurm` against a one-machine Slurm cluster
# it starts and stops (Debian slurm-wlm and munge, root; else it exits 77: skipped, with the reason).
# Label slurm-slow: it re-runs `run` and `merge` end to end, whose own tests run under the sanitizers.
add_test(NAME Slurm.Cluster COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_test.sh $<TARGET_FILE:sotbench> ${SOTBENCH_TINY_ROOT} ${SOTBENCH_ROOT})
set_tests_properties(Slurm.Cluster PROPERTIES LABELS slurm-slow FIXTURES_REQUIRED tiny_dataset SKIP_RETURN_CODE 77 TIMEOUT 400)

# Google Benchmark programs: tests/benchmarks/bench_*.cpp, one program each (not run by ctest).
function(sotbench_benchmark name)
  add_executable(${name} benchmarks/${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} benchmark::benchmark sotbench_warnings)
  target_compile_definitions(${name} PRIVATE SOTBENCH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  if(TARGET sotbench_learned)
    add_dependencies(${name} sotbench_learned)
  endif()
endfunction()
if(SOTBENCH_BENCHMARKS)
  sotbench_benchmark(bench_tables sotbench_nuscenes)
  sotbench_benchmark(bench_camera sotbench_synth)
  sotbench_benchmark(bench_generator sotbench_synth)
  sotbench_benchmark(bench_overlap sotbench_eval)
  sotbench_benchmark(bench_eval sotbench_eval)
  sotbench_benchmark(bench_cues sotbench_cues sotbench_nuscenes)
  sotbench_benchmark(bench_npy_dict sotbench_cues)
  sotbench_benchmark(bench_trackers sotbench_runner sotbench_trackers sotbench_cues sotbench_nuscenes)
  target_compile_definitions(bench_trackers PRIVATE SOTBENCH_TINY_ROOT="${SOTBENCH_TINY_ROOT}")
  sotbench_benchmark(bench_m2track sotbench_runner sotbench_trackers sotbench_cues sotbench_nuscenes)
  target_compile_definitions(bench_m2track PRIVATE SOTBENCH_TINY_ROOT="${SOTBENCH_TINY_ROOT}")
  # m2track-style per category with its fallback share and time per frame, which `sotbench run` does
  # not report (a plain program over tests/support/tracker_scoring.hpp).
  add_executable(score_m2track benchmarks/score_m2track.cpp)
  target_link_libraries(score_m2track PRIVATE sotbench_runner sotbench_eval sotbench_nuscenes sotbench_warnings)
  sotbench_benchmark(bench_external sotbench_trackers)
  sotbench_benchmark(bench_track_cache sotbench_runner sotbench_cues sotbench_nuscenes)
  if(SOTBENCH_HAVE_TORCH)
    sotbench_benchmark(bench_learned sotbench_trackers)
  endif()
endif()

# scripts/claims.py: pytest over hand-made reports (tests/scripts). Needs a python3 with pytest
# (Debian python3-pytest, scripts/setup.sh): the first python3 on PATH, else /usr/bin/python3 (a
# pyenv or venv python3 may lack the Debian package); without one the test is not registered.
find_program(SOTBENCH_PYTHON3 python3)
set(SOTBENCH_PYTEST_PYTHON "")
foreach(candidate ${SOTBENCH_PYTHON3} /usr/bin/python3)
  if(NOT SOTBENCH_PYTEST_PYTHON AND EXISTS "${candidate}")
    execute_process(COMMAND "${candidate}" -c "import pytest" RESULT_VARIABLE has_pytest OUTPUT_QUIET ERROR_QUIET)
    if(has_pytest EQUAL 0)
      set(SOTBENCH_PYTEST_PYTHON "${candidate}")
    endif()
  endif()
endforeach()
if(SOTBENCH_PYTEST_PYTHON)
  add_test(NAME scripts.claims COMMAND ${SOTBENCH_PYTEST_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/scripts)
  # No bytecode: __pycache__ would land in the source tree.
  set_tests_properties(scripts.claims PROPERTIES LABELS scripts
                       ENVIRONMENT "SOTBENCH_SOURCE_ROOT=${SOTBENCH_ROOT};PYTHONDONTWRITEBYTECODE=1")
else()
  message(STATUS "scripts.claims not registered: no python3 with pytest (apt-get install python3-pytest)")
endif()

# tests/data/mvp-npy/make_files.py --check: the committed .npy fixtures of the np.save'd-dict
# reader are byte for byte what numpy writes. Run by the first python3 with numpy (PATH, then
# /usr/bin/python3); the script exits 77 (skipped) without numpy or under numpy 2, whose pickles
# name other modules; with no python3 at all the test is not registered.
set(SOTBENCH_NUMPY_PYTHON "")
foreach(candidate ${SOTBENCH_PYTHON3} /usr/bin/python3)
  if(NOT SOTBENCH_NUMPY_PYTHON AND EXISTS "${candidate}")
    execute_process(COMMAND "${candidate}" -c "import numpy" RESULT_VARIABLE has_numpy OUTPUT_QUIET ERROR_QUIET)
    if(has_numpy EQUAL 0)
      set(SOTBENCH_NUMPY_PYTHON "${candidate}")
    endif()
  endif()
endforeach()
if(NOT SOTBENCH_NUMPY_PYTHON AND SOTBENCH_PYTHON3)
  set(SOTBENCH_NUMPY_PYTHON "${SOTBENCH_PYTHON3}")
endif()
if(SOTBENCH_NUMPY_PYTHON)
  add_test(NAME data.mvp_npy_files COMMAND ${SOTBENCH_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/data/mvp-npy/make_files.py --check)
  set_tests_properties(data.mvp_npy_files PROPERTIES LABELS core SKIP_RETURN_CODE 77 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endif()

# The Python module (src/python): pytest over tests/python, one ctest per file, each comparing the
# module with the matching command on the tiny fixture. Registered when the module is built and
# its interpreter has pytest and numpy (Debian python3-pytest, python3-numpy: scripts/setup.sh).
if(SOTBENCH_HAVE_PYTHON)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import pytest, numpy" RESULT_VARIABLE has_pytest OUTPUT_QUIET ERROR_QUIET)
  if(has_pytest EQUAL 0)
    file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/python-tmp)  # pytest's --basetemp needs its parent
    foreach(file ${python_tests})
      get_filename_component(name ${file} NAME_WE)
      add_test(NAME python.${name}
               COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider --basetemp=${CMAKE_CURRENT_BINARY_DIR}/python-tmp/${name} ${file})
      # No bytecode: __pycache__ would land in the source tree.
      set_tests_properties(python.${name} PROPERTIES LABELS python FIXTURES_REQUIRED tiny_dataset
        ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python:${CMAKE_CURRENT_SOURCE_DIR}/python;SOTBENCH_BINARY=$<TARGET_FILE:sotbench>;SOTBENCH_TINY_ROOT=${SOTBENCH_TINY_ROOT};SOTBENCH_SOURCE_ROOT=${SOTBENCH_ROOT};SOTBENCH_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
    endforeach()
  else()
    message(STATUS "the Python module's tests are not registered: ${Python3_EXECUTABLE} lacks pytest or numpy (bash scripts/setup.sh)")
  endif()
endif()
