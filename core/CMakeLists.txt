# core/: the library, by layer (docs/layout.md). Nothing here includes gRPC or a generated .pb.h,
# and only vts_training includes LibTorch.
#   vts_core      util, domains, oracle models, belief and filter, planner, agent
#   vts_models    bundle format, torch-free learned models, model loader and the agent options a
#                 bundle's manifest carries (agent/tuned_options.cc)
#   vts_eval      the evaluation harness (episodes, reports, pictures), for vts-eval and vts-client
#   vts_quick_eval  seeded Floor episodes on any model (torch-free), for vts-train
#   vts_training  LibTorch networks, data and trainers (only when VTS_WITH_TORCH found LibTorch)
#   vts_command_line  how every binary parses its flags (util/command_line.h) and checks the
#                     ranges of its numeric flags (util/flag_ranges.h)
add_library(vts_core
  util/percentile.cc
  util/progress_bar.cc
  util/thread_team.cc
  util/weighted_draw.cc
  domain/detour_field.cc
  domain/domain_factory.cc
  domain/floor_positioning.cc
  domain/hallway_renderer.cc
  domain/image_dataset.cc
  domain/geodesic_field.cc
  domain/light_dark.cc
  domain/world.cc
  domain/world_geometry.cc
  domain/world_sensor.cc
  domain/world_spec.cc
  models/floor_oracle_model.cc
  models/oracle_factory.cc
  models/timed_observation_model.cc
  models/world_analytic_model.cc
  belief/particle_belief.cc
  belief/particle_filter.cc
  planner/pft_dpw.cc
  planner/planner_options.cc
  planner/search_tree.cc
  agent/agent.cc
)
target_include_directories(vts_core PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(vts_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(vts_core
  PUBLIC Eigen3::Eigen absl::status absl::statusor absl::strings Threads::Threads
         opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE vts_warnings absl::str_format)

add_library(vts_models
  agent/tuned_options.cc
  models/bundle.cc
  models/lightdark_arch.cc
  models/lightdark_model.cc
  models/manifest_fields.cc
  models/mlp.cc
  models/mlp_floor_model.cc
  models/model_loader.cc
  models/model_repository.cc
  models/world_bundle.cc
  models/world_mlp_model.cc
)
target_link_libraries(vts_models
  PUBLIC vts_core nlohmann_json::nlohmann_json absl::status absl::statusor absl::strings
  PRIVATE vts_warnings)

add_library(vts_eval
  domain/floor_render.cc
  domain/light_dark_render.cc
  domain/world_render.cc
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

add_library(vts_quick_eval training/quick_eval.cc)
target_link_libraries(vts_quick_eval PUBLIC vts_models vts_eval Threads::Threads PRIVATE vts_warnings)

add_library(vts_command_line util/command_line.cc util/flag_ranges.cc)
target_include_directories(vts_command_line PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vts_command_line
  PUBLIC absl::flags absl::status absl::strings absl::span
  PRIVATE absl::flags_config absl::flags_parse absl::flags_usage vts_warnings)

if(Torch_FOUND)
  add_library(vts_training
    training/cvae_net.cc
    training/floor_data.cc
    training/floor_nets.cc
    training/floor_trainer.cc
    training/lightdark_data.cc
    training/lightdark_nets.cc
    training/lightdark_trainer.cc
    training/mlp_net.cc
    training/mlp_zpg.cc
    training/proposal_net.cc
    training/torch_runtime.cc
    training/train_loop.cc
    training/world_data.cc
    training/world_trainer.cc
  )
  target_link_libraries(vts_training PUBLIC vts_models ${TORCH_LIBRARIES} PRIVATE vts_warnings)
  target_compile_definitions(vts_training PRIVATE VTS_GIT_VERSION="${VTS_GIT_VERSION}")
  # LibTorch's headers trip -Wpedantic/-Wextra; keep our warnings on our code only.
  target_compile_options(vts_training PRIVATE -Wno-pedantic -Wno-extra -Wno-unused-parameter)
endif()
