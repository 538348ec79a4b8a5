add_executable(vts-eval vts_eval.cc)
target_link_libraries(vts-eval PRIVATE vts_eval vts_models vts_warnings absl::flags absl::flags_parse)
