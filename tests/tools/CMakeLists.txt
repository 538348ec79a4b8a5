# Tests of tools/: vts-eval's first episode replays exactly (same seed, same actions).
add_test(NAME eval_first_episode_replays
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/eval_replay_test.py
                 --eval_bin $<TARGET_FILE:vts-eval>)

# vts-train --world F --check: the summary of a valid world file, the refusals of broken ones.
if(TARGET vts-train)
  add_test(NAME train_world_check
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/world_check_test.py
                   --train_bin $<TARGET_FILE:vts-train>)
endif()
