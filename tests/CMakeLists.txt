# tests/ mirrors the source tree: one GoogleTest binary per test file, and the process-level tests
# (Python harnesses that start the real binaries) beside the code they drive. One CMakeLists.txt
# per folder.
find_package(GTest REQUIRED)
include(GoogleTest)

set(VTS_TEST_TIMEOUT_SCALE 1 CACHE STRING "Multiplies the process-level tests' timeouts (sanitizer builds)")
math(EXPR vts_service_timeout "180 * ${VTS_TEST_TIMEOUT_SCALE}")

# vts_add_test(<name_test> [LIBS ...]) in tests/<dir>/: the binary of <name_test>.cc, named after its
# path below tests/ (tests/core/planner/pft_dpw_test.cc → core_planner_pft_dpw_test).
# VTS_SOURCE_DIR finds the repository's models/ and testdata.
function(vts_add_test source)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(RELATIVE_PATH path ${PROJECT_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR}/${source})
  string(REPLACE "/" "_" target "${path}")
  add_executable(${target} ${source}.cc)
  target_link_libraries(${target} PRIVATE vts_core vts_warnings GTest::gtest GTest::gtest_main GTest::gmock ${ARG_LIBS})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE VTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(testing)
add_subdirectory(core)
add_subdirectory(wire)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(tools)
add_subdirectory(deploy)
add_subdirectory(docs)
