# Benchmarks of the learned observation models (included from bench/CMakeLists.txt).
find_package(benchmark REQUIRED)
add_executable(vts-bench-learned ${CMAKE_CURRENT_LIST_DIR}/learned_bench.cc)
target_link_libraries(vts-bench-learned PRIVATE vts_models vts_quick_eval vts_warnings
  benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(vts-bench-learned PRIVATE VTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET vts_training)
  find_package(Torch REQUIRED)  # imported targets are directory-scoped
  add_executable(vts-bench-train ${CMAKE_CURRENT_LIST_DIR}/learned_train_bench.cc)
  target_link_libraries(vts-bench-train PRIVATE vts_training benchmark::benchmark
    benchmark::benchmark_main)
  target_compile_options(vts-bench-train PRIVATE -Wno-pedantic)
endif()
