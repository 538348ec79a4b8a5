# Learned observation models (included from core/CMakeLists.txt).
#   vts_models    bundle format, torch-free Eigen/AVX2 inference, model loader and the agent
#                 options a bundle's manifest carries (links vts_core only)
#   vts_quick_eval  seeded Floor episodes on any model (torch-free)
#   vts_training  LibTorch networks, data and trainer: the only target that finds Torch
#   vts-train     the trainer binary
add_library(vts_models
  agent/tuned_options.cc
  models/bundle.cc
  models/mlp.cc
  models/mlp_floor_model.cc
  models/model_loader.cc
  models/model_repository.cc
)
target_link_libraries(vts_models
  PUBLIC vts_core nlohmann_json::nlohmann_json absl::status absl::statusor absl::strings
  PRIVATE vts_warnings)

add_library(vts_quick_eval training/quick_eval.cc)
target_link_libraries(vts_quick_eval PUBLIC vts_models Threads::Threads PRIVATE vts_warnings)

if(VTS_WITH_TORCH)
  find_package(Torch QUIET)
endif()
if(Torch_FOUND)
  add_library(vts_training
    training/floor_data.cc
    training/floor_nets.cc
    training/floor_trainer.cc
    training/torch_runtime.cc
    training/train_loop.cc
  )
  target_link_libraries(vts_training PUBLIC vts_models ${TORCH_LIBRARIES} PRIVATE vts_warnings)
  target_compile_definitions(vts_training PRIVATE VTS_GIT_VERSION="${VTS_GIT_VERSION}")
  # LibTorch's headers trip -Wpedantic/-Wextra; keep our warnings on our code only.
  target_compile_options(vts_training PRIVATE -Wno-pedantic -Wno-extra -Wno-unused-parameter)
  add_library(vts_torch ALIAS vts_training)

  add_executable(vts-train ${PROJECT_SOURCE_DIR}/tools/vts_train.cc)
  target_link_libraries(vts-train PRIVATE vts_training vts_quick_eval vts_warnings absl::flags
                        absl::flags_parse absl::flags_usage)
  target_compile_options(vts-train PRIVATE -Wno-pedantic)
else()
  message(STATUS "LibTorch not found or VTS_WITH_TORCH off: vts_training and vts-train are not built")
endif()
