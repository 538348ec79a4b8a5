# tools/: the in-process command lines. vts-eval (the paper's evaluation protocol),
# vts-localization (how much one Light-Dark observation localizes), vts-curves (anytime curves as
# a PNG) and, with LibTorch, vts-train.
add_executable(vts-eval vts_eval.cc)
target_link_libraries(vts-eval PRIVATE vts_eval vts_models vts_warnings vts_command_line)

add_executable(vts-localization vts_localization.cc)
target_link_libraries(vts-localization PRIVATE vts_core vts_models vts_warnings vts_command_line)

add_executable(vts-curves vts_curves.cc)
target_link_libraries(vts-curves PRIVATE vts_warnings vts_command_line absl::strings
                      absl::str_format absl::status opencv_core opencv_imgproc opencv_imgcodecs)

if(TARGET vts_training)
  add_executable(vts-train vts_train.cc)
  target_link_libraries(vts-train PRIVATE vts_training vts_quick_eval vts_warnings vts_command_line)
  target_compile_options(vts-train PRIVATE -Wno-pedantic)
endif()
