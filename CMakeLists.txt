cmake_minimum_required(VERSION 3.22)
project(vts VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(VTS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VTS_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
# The one option on what the code can do: the LibTorch trainer (vts_training, vts-train).
option(VTS_WITH_TORCH "Build the LibTorch trainer when LibTorch is installed" ON)
# scripts/fuzz.sh: the libFuzzer targets of fuzz/, in a clang build tree of their own.
option(VTS_FUZZ "Build the libFuzzer targets (clang only) instead of registering their ctest runs" OFF)
# scripts/sanitize.sh: "address,undefined" or "thread" instruments our code (not the Debian
# libraries it links).
set(VTS_SANITIZE "" CACHE STRING "-fsanitize= value for every target, empty for none")
if(VTS_SANITIZE)
  add_compile_options(-fsanitize=${VTS_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${VTS_SANITIZE})
endif()

# Warnings apply to our own targets only (vts_warnings), not to third-party headers.
add_library(vts_warnings INTERFACE)
# -Wno-array-bounds: GCC 12 reports false positives inside Eigen's SSE loads of fixed-size vectors.
target_compile_options(vts_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter -Wno-array-bounds)

find_package(absl REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
# Found here so that its imported targets are visible in every folder that links vts_training.
if(VTS_WITH_TORCH)
  find_package(Torch QUIET)
endif()
if(NOT Torch_FOUND)
  message(STATUS "LibTorch not found or VTS_WITH_TORCH off: vts_training and vts-train are not built")
endif()

# -DVTS_GIT_VERSION=... names a build made without .git (the image's build stage).
if(NOT VTS_GIT_VERSION)
  execute_process(COMMAND git describe --always --dirty WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                  OUTPUT_VARIABLE VTS_GIT_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
if(NOT VTS_GIT_VERSION)
  set(VTS_GIT_VERSION "unknown")
endif()

# Layers in dependency order: core/ (vts_core, vts_models, vts_eval, vts_training) → proto/ →
# wire/ → server/ and client/; tools/ holds the in-process binaries.
add_subdirectory(core)
add_subdirectory(proto)
add_subdirectory(wire)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(tools)

if(VTS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VTS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
# The fuzz targets (VTS_FUZZ) or, in a normal tree with tests, their ctest runs.
add_subdirectory(fuzz)
