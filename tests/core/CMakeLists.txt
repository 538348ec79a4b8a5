# Tests of core/, one binary per file of the library.
vts_add_test(util/command_line_test LIBS vts_command_line)
vts_add_test(domain/floor_positioning_test)
vts_add_test(domain/floor_render_test LIBS vts_eval)
vts_add_test(domain/light_dark_test)
vts_add_test(domain/world_test LIBS vts_eval)
vts_add_test(domain/detour_field_test)
vts_add_test(domain/hallway_renderer_test)
vts_add_test(domain/light_dark_render_test LIBS vts_eval)
vts_add_test(domain/image_dataset_test)
vts_add_test(models/floor_oracle_model_test)
vts_add_test(models/timed_observation_model_test)
vts_add_test(models/world_analytic_model_test)
vts_add_test(models/world_mlp_model_test LIBS vts_models)
vts_add_test(models/mlp_test LIBS vts_models)
vts_add_test(models/model_repository_test LIBS vts_models)
vts_add_test(models/bundle_test LIBS vts_models)
vts_add_test(models/mlp_floor_model_test LIBS vts_models vts_quick_eval)
vts_add_test(models/lightdark_model_test LIBS vts_models vts_eval)
vts_add_test(belief/particle_filter_test)
vts_add_test(planner/pft_dpw_test)
vts_add_test(planner/pft_dpw_rules_test)
vts_add_test(util/thread_team_test)
vts_add_test(agent/agent_test)
vts_add_test(agent/tuned_options_test LIBS vts_models)
vts_add_test(eval/episode_runner_test LIBS vts_eval)
vts_add_test(eval/render_test LIBS vts_eval)

if(TARGET vts_training)
  vts_add_test(training/floor_nets_test LIBS vts_training)
  vts_add_test(training/floor_trainer_test LIBS vts_training vts_quick_eval)
  vts_add_test(training/lightdark_training_test LIBS vts_training vts_models)
  vts_add_test(training/world_trainer_test LIBS vts_training vts_models)
  # LibTorch's headers trip -Wpedantic/-Wextra.
  foreach(t core_training_floor_nets_test core_training_floor_trainer_test
            core_training_lightdark_training_test core_training_world_trainer_test)
    target_compile_options(${t} PRIVATE -Wno-pedantic -Wno-extra -Wno-unused-parameter)
  endforeach()
endif()

# Every binary's --help lists its own flags (util/command_line.h sets abseil's usage filter).
set(vts_help_specs
    $<TARGET_FILE:vts-eval>=model_dir,planner $<TARGET_FILE:vts-localization>=model_dir
    $<TARGET_FILE:vts-server>=listen,models $<TARGET_FILE:vts-client>=server,model,tls_ca_file
    $<TARGET_FILE:vts-loadgen>=server,model,tls_ca_file $<TARGET_FILE:vts-health>=service,tls_ca_file
    $<TARGET_FILE:vts-world>=domain $<TARGET_FILE:vts-curves>=table)
if(TARGET vts-train)
  list(APPEND vts_help_specs $<TARGET_FILE:vts-train>=model_dir,eval_only)
endif()
add_test(NAME command_line_help_lists_own_flags
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/util/help_flags_test.py ${vts_help_specs})
# Every numeric flag has a range (util/flag_ranges.h): out of it, the binary refuses to start.
add_test(NAME command_line_flags_out_of_range_refused
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/util/flag_ranges_test.py
                 --server_bin $<TARGET_FILE:vts-server> --client_bin $<TARGET_FILE:vts-client>
                 --loadgen_bin $<TARGET_FILE:vts-loadgen> --health_bin $<TARGET_FILE:vts-health>
                 --workdir ${CMAKE_BINARY_DIR}/tests/flag_ranges_runs)
