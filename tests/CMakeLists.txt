find_package(GTest REQUIRED)
include(GoogleTest)

# vts_add_test(<path/name_test> [LIBS ...]): one GoogleTest binary per test file, mirroring the
# source tree (tests/core/planner/pft_dpw_test.cc → target core_planner_pft_dpw_test).
function(vts_add_test source)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  string(REPLACE "/" "_" target "${source}")
  add_executable(${target} ${source}.cc)
  target_link_libraries(${target} PRIVATE vts_core vts_warnings GTest::gtest GTest::gtest_main GTest::gmock ${ARG_LIBS})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

vts_add_test(core/domain/floor_positioning_test)
vts_add_test(core/domain/floor_render_test LIBS vts_eval)
vts_add_test(core/belief/particle_filter_test)
vts_add_test(core/planner/pft_dpw_test)
vts_add_test(core/planner/pft_dpw_rules_test)
vts_add_test(core/util/thread_team_test)
vts_add_test(testing/test_doubles_test)
vts_add_test(core/models/floor_oracle_model_test)
vts_add_test(core/models/timed_observation_model_test)
vts_add_test(core/agent/agent_test)
vts_add_test(core/eval/episode_runner_test LIBS vts_eval)
vts_add_test(core/eval/render_test LIBS vts_eval)
# No file names the spec folder outside the repository; every docs/<name>.md §N pointer resolves.
add_test(NAME docs_self_contained
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/self_contained_test.py
                 --root ${PROJECT_SOURCE_DIR})
add_test(NAME eval_first_episode_replays
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/eval_replay_test.py
                 --eval_bin $<TARGET_FILE:vts-eval>)

include(${CMAKE_CURRENT_SOURCE_DIR}/learned.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/lightdark_learned.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/lightdark.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/service.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/fleet.cmake OPTIONAL)
