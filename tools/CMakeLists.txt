add_library(vts_tools model_source.cc)
target_link_libraries(vts_tools PUBLIC vts_core PRIVATE vts_warnings)

add_executable(vts-eval vts_eval.cc)
target_link_libraries(vts-eval PRIVATE vts_eval vts_tools vts_warnings absl::flags absl::flags_parse)
