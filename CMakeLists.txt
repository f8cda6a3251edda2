cmake_minimum_required(VERSION 3.22)
project(sotbench VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  message(STATUS "No build type given; using Release (pass -DCMAKE_BUILD_TYPE=... to change)")
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Unity builds: each library and test program compiles its sources in batches of 8 per
# translation unit, so the heavy headers (CLI11, nlohmann-json, Eigen, OpenCV, GoogleTest, libtorch)
# are parsed once a batch: a cold build takes half the CPU time. -DCMAKE_UNITY_BUILD=OFF compiles
# file by file (quicker rebuilds after editing one file).
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()
if(NOT DEFINED CMAKE_UNITY_BUILD_BATCH_SIZE)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

option(SOTBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SOTBENCH_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SOTBENCH_TORCH "Build the learned trackers (p2p-lite, m2track-lite) and `sotbench train` with Debian's libtorch (libtorch-dev)" ON)
option(SOTBENCH_PYTHON "Build the Python module sotbench (pybind11-dev, python3-dev; src/python)" ON)
option(SOTBENCH_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang: CXX=clang++; see scripts/fuzz.sh)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(simdjson REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(ZLIB REQUIRED)  # inflate and CRC-32: zip checks of torch files, PNG masks checked before libpng
find_package(GTest REQUIRED)
if(SOTBENCH_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
# libtorch (C++ API, CPU) for src/trackers/learned: optional but on by default. Without it the
# learned trackers are not registered and `sotbench train` says why.
set(SOTBENCH_HAVE_TORCH OFF)
set(SOTBENCH_TORCH_MISSING_REASON "")
if(SOTBENCH_TORCH)
  find_package(Torch QUIET)
  if(Torch_FOUND OR TORCH_FOUND)
    set(SOTBENCH_HAVE_TORCH ON)
    message(STATUS "libtorch found (${Torch_DIR}): building the learned trackers p2p-lite, m2track-lite and `sotbench train`")
  else()
    set(SOTBENCH_TORCH_MISSING_REASON "built without libtorch: find_package(Torch) failed (install libtorch-dev: bash scripts/setup.sh)")
    message(STATUS "libtorch NOT found: the learned trackers p2p-lite, m2track-lite and `sotbench train` are left out (install libtorch-dev: bash scripts/setup.sh)")
  endif()
else()
  set(SOTBENCH_TORCH_MISSING_REASON "built with -DSOTBENCH_TORCH=OFF")
  message(STATUS "SOTBENCH_TORCH=OFF: the learned trackers p2p-lite, m2track-lite and `sotbench train` are left out")
endif()

# The Python module (src/python): optional but on by default; left out, with the reason, when
# pybind11 or Python's headers are missing.
set(SOTBENCH_HAVE_PYTHON OFF)
if(SOTBENCH_PYTHON)
  # Debian's interpreter, whose numpy, pytest and torch are the packages scripts/setup.sh installs
  # (a python3 of pyenv or a venv earlier on PATH has none of them); -DPython3_EXECUTABLE=... picks another.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    set(SOTBENCH_HAVE_PYTHON ON)
    message(STATUS "pybind11 ${pybind11_VERSION} and Python ${Python3_VERSION} found: building the Python module sotbench (build/python)")
  else()
    message(STATUS "pybind11 or Python's headers NOT found: the Python module sotbench is left out (install pybind11-dev python3-dev: bash scripts/setup.sh)")
  endif()
endif()

# Modules: parts built as their own shared object and loaded when first used (src/core/modules.hpp).
# The learned trackers are one, so that libtorch is loaded only by the commands that use it. Their
# objects link the static libraries below, so those are position-independent code in such a build
# (-fno-semantic-interposition keeps the inlining of a non-PIC build).
set(SOTBENCH_MODULE_DIR ${CMAKE_BINARY_DIR}/src/cli)
set(SOTBENCH_MODULES "")
if(SOTBENCH_HAVE_TORCH)
  list(APPEND SOTBENCH_MODULES sotbench_learned)
endif()
if(SOTBENCH_HAVE_TORCH OR SOTBENCH_HAVE_PYTHON)  # the module and the Python extension link the static libraries
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

# Warnings as errors on our own targets only.
add_library(sotbench_warnings INTERFACE)
target_compile_options(sotbench_warnings INTERFACE
  -Wall -Wextra -Werror -Wshadow -Wpedantic -Wnon-virtual-dtor -Woverloaded-virtual -Wconversion)
# clang's -Wconversion also implies -Wsign-conversion, which GCC's does not: keep one warning set
# on both compilers (clang builds the fuzz targets, scripts/fuzz.sh).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  target_compile_options(sotbench_warnings INTERFACE -Wno-sign-conversion)
endif()
if(SOTBENCH_SANITIZE)
  # -O1 with line tables only (-g1): about half the compile time of -O2 -g, and the sanitizers'
  # stack traces still name file and line. These come after the build type's flags, so they win.
  add_compile_options(-O1 -g1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Includes are written from the project root: "src/core/box.hpp", "datasets/nuscenes/reader.hpp".
set(SOTBENCH_ROOT ${CMAKE_CURRENT_SOURCE_DIR})

# One folder = one library, in data-flow order; each links only libraries listed before it
# (README.md, "Architecture").
enable_testing()
add_subdirectory(src/core)
add_subdirectory(src/contracts)
add_subdirectory(src/masks)
add_subdirectory(datasets/nuscenes)
add_subdirectory(datasets/synth)
add_subdirectory(src/cues)
add_subdirectory(src/trackers)
add_subdirectory(src/training)
add_subdirectory(src/runner)
add_subdirectory(eval)
add_subdirectory(src/app)
add_subdirectory(src/cli)
if(SOTBENCH_HAVE_PYTHON)
  add_subdirectory(src/python)
endif()
add_subdirectory(tests)
if(SOTBENCH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
