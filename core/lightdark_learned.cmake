# Learned 3D Light-Dark observation models (included at the end of core/CMakeLists.txt, after
# learned.cmake). Inference is torch-free and joins vts_models; the trainer joins vts_training.
if(TARGET vts_models)
  target_sources(vts_models PRIVATE models/lightdark_arch.cc models/lightdark_model.cc)
endif()
if(TARGET vts_training)
  target_sources(vts_training PRIVATE
    training/lightdark_data.cc
    training/lightdark_nets.cc
    training/lightdark_trainer.cc
  )
endif()
