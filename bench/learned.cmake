# Benchmarks of the learned observation models (included from bench/CMakeLists.txt).
find_package(benchmark REQUIRED)
add_executable(learned_bench ${CMAKE_CURRENT_LIST_DIR}/learned_bench.cc)
target_link_libraries(learned_bench PRIVATE vts_models vts_quick_eval vts_warnings
  benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(learned_bench PRIVATE VTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(learned_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
if(TARGET vts_training)
  find_package(Torch REQUIRED)  # imported targets are directory-scoped
  add_executable(learned_train_bench ${CMAKE_CURRENT_LIST_DIR}/learned_train_bench.cc)
  target_link_libraries(learned_train_bench PRIVATE vts_training benchmark::benchmark
    benchmark::benchmark_main)
  target_compile_options(learned_train_bench PRIVATE -Wno-pedantic)
  set_target_properties(learned_train_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endif()
