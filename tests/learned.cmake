# Tests of the learned observation models (included from tests/CMakeLists.txt).
vts_add_test(core/models/mlp_test LIBS vts_models)
vts_add_test(core/models/bundle_test LIBS vts_models)
vts_add_test(core/models/model_repository_test LIBS vts_models)
vts_add_test(core/models/mlp_floor_model_test LIBS vts_models vts_quick_eval)
target_compile_definitions(core_models_mlp_floor_model_test PRIVATE
  VTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vts_add_test(core/agent/tuned_options_test LIBS vts_models)
target_compile_definitions(core_agent_tuned_options_test PRIVATE VTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET vts_training)
  # Torch's imported targets are directory-scoped: find it here too.
  find_package(Torch REQUIRED)
  vts_add_test(core/training/floor_nets_test LIBS vts_training)
  vts_add_test(core/training/floor_trainer_test LIBS vts_training vts_quick_eval)
  target_compile_options(core_training_floor_nets_test PRIVATE -Wno-pedantic -Wno-extra)
  target_compile_options(core_training_floor_trainer_test PRIVATE -Wno-pedantic -Wno-extra)
endif()
