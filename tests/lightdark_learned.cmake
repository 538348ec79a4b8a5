# Learned 3D Light-Dark model tests (include from tests/CMakeLists.txt after learned.cmake).
vts_add_test(core/models/lightdark_model_test LIBS vts_models vts_eval)
target_compile_definitions(core_models_lightdark_model_test PRIVATE VTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET vts_training)
  find_package(Torch REQUIRED)  # imported targets are directory-scoped
  vts_add_test(core/training/lightdark_training_test LIBS vts_training vts_models)
  target_compile_options(core_training_lightdark_training_test PRIVATE -Wno-pedantic -Wno-extra -Wno-unused-parameter)
endif()
