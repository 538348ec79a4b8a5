# libFuzzer targets (docs/service.md, "Fuzzing").
#
# In a clang build tree configured by scripts/fuzz.sh (-DVTS_FUZZ=ON, every library of ours built
# with -fsanitize=fuzzer-no-link,address,undefined; the Debian libraries, built with GCC against
# libstdc++, link unchanged) this folder builds
#   fuzz_request  fuzz_image  fuzz_session  fuzz_snapshot  fuzz_metrics   the targets (one
#                 *_fuzzer.cc each)
#   fuzz_seeds    writes the committed seed corpus fuzz/corpus/TARGET/
# In the normal (GCC) tree with tests on, it registers the ctest runs instead, when clang and its
# fuzzer runtime are installed: fuzz_build (a fixture: scripts/fuzz.sh build into
# build/fuzz-build/) and fuzz_TARGET (scripts/fuzz.sh check TARGET VTS_FUZZ_RUNS_TARGET), each
# replaying the committed corpus read-only and then running a fixed number of executions.
set(VTS_FUZZ_TARGETS request image session snapshot metrics)

if(NOT VTS_FUZZ)
  # Sanitizer trees (scripts/sanitize.sh) leave them out: the fuzz runs carry ASan and UBSan.
  if(NOT VTS_BUILD_TESTS OR VTS_SANITIZE)
    return()
  endif()
  find_program(VTS_CLANGXX clang++)
  if(VTS_CLANGXX)
    execute_process(COMMAND ${VTS_CLANGXX} -print-resource-dir OUTPUT_VARIABLE clang_resources
                    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    file(GLOB clang_fuzzer_runtime "${clang_resources}/lib/linux/libclang_rt.fuzzer-*.a")
  endif()
  if(NOT clang_fuzzer_runtime)
    message(STATUS "clang++ or its libFuzzer runtime (libclang-rt-14-dev) missing: no fuzz tests")
    return()
  endif()
  # A fixed -seed, a fixed count of executions, the committed corpus alone and no clock or
  # thread timing inside the targets: every CI run executes the very same inputs on any machine,
  # so a red run is a regression that reproduces, not a lucky new find. Long runs
  # (scripts/fuzz.sh TARGET SECONDS) draw their own seeds and explore. The counts keep each run
  # well under a minute on the 2-core machine (docs/service.md, "Fuzzing").
  set(VTS_FUZZ_RUNS_request 800000 CACHE STRING "Executions of ctest's fuzz_request in all")
  set(VTS_FUZZ_RUNS_image 200000 CACHE STRING "Executions of ctest's fuzz_image in all")
  set(VTS_FUZZ_RUNS_session 6000 CACHE STRING "Executions of ctest's fuzz_session in all")
  set(VTS_FUZZ_RUNS_snapshot 60000 CACHE STRING "Executions of ctest's fuzz_snapshot in all")
  set(VTS_FUZZ_RUNS_metrics 200000 CACHE STRING "Executions of ctest's fuzz_metrics in all")
  set(fuzz_env FUZZ_BUILD_DIR=${CMAKE_BINARY_DIR}/fuzz-build)
  add_test(NAME fuzz_build COMMAND ${CMAKE_COMMAND} -E env ${fuzz_env}
                                   ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh build
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(fuzz_build PROPERTIES FIXTURES_SETUP vts_fuzz_build TIMEOUT 1800)
  foreach(name ${VTS_FUZZ_TARGETS})
    add_test(NAME fuzz_${name}
             COMMAND ${CMAKE_COMMAND} -E env ${fuzz_env} FUZZ_NO_BUILD=1
                     ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh check ${name} ${VTS_FUZZ_RUNS_${name}}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(fuzz_${name} PROPERTIES FIXTURES_REQUIRED vts_fuzz_build TIMEOUT 600)
  endforeach()
  return()
endif()

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "VTS_FUZZ needs clang++ (scripts/fuzz.sh configures it)")
endif()
find_package(ZLIB REQUIRED)

add_library(vts_fuzz_env INTERFACE)
target_link_libraries(vts_fuzz_env INTERFACE vts_server vts_warnings)
target_compile_definitions(vts_fuzz_env INTERFACE VTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

foreach(name ${VTS_FUZZ_TARGETS})
  add_executable(fuzz_${name} ${name}_fuzzer.cc)
  target_link_libraries(fuzz_${name} PRIVATE vts_fuzz_env)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_image PRIVATE ZLIB::ZLIB)

add_executable(fuzz_seeds make_seeds.cc)
target_link_libraries(fuzz_seeds PRIVATE vts_fuzz_env)

add_custom_target(fuzz_all DEPENDS fuzz_request fuzz_image fuzz_session fuzz_snapshot fuzz_metrics
                                    fuzz_seeds)
