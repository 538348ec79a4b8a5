# vts_core: domains, belief and filter, planner, oracle models, agent and evaluation.
# Depends on Eigen, abseil and OpenCV only; never on gRPC, protobuf or LibTorch.
add_library(vts_core
  agent/agent.cc
  util/progress_bar.cc
  util/thread_team.cc
  belief/particle_belief.cc
  belief/particle_filter.cc
  domain/domain_factory.cc
  domain/floor_positioning.cc
  models/floor_oracle_model.cc
  models/oracle_factory.cc
  models/timed_observation_model.cc
  planner/pft_dpw.cc
  planner/planner_options.cc
  planner/search_tree.cc
)
target_include_directories(vts_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vts_core
  PUBLIC Eigen3::Eigen absl::status absl::statusor absl::strings Threads::Threads
  PRIVATE vts_warnings)

# vts_eval: the evaluation harness (episodes, reports, pictures), shared by vts-eval and vts-client.
add_library(vts_eval
  domain/floor_render.cc
  domain/map_picture.cc
  eval/belief_spread.cc
  eval/environment.cc
  eval/episode_runner.cc
  eval/local_controller.cc
  eval/q_chart.cc
  eval/render.cc
  eval/report.cc
)
target_link_libraries(vts_eval
  PUBLIC vts_core nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE vts_warnings absl::str_format)

include(${CMAKE_CURRENT_SOURCE_DIR}/learned.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/lightdark.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/lightdark_learned.cmake OPTIONAL)
