# Learned Light-Dark model benchmarks (include from bench/CMakeLists.txt after lightdark.cmake).
find_package(benchmark REQUIRED)
add_executable(vts-bench-lightdark-learned ${CMAKE_CURRENT_LIST_DIR}/lightdark_learned_bench.cc)
target_link_libraries(vts-bench-lightdark-learned PRIVATE vts_models vts_core vts_warnings benchmark::benchmark_main)
target_compile_definitions(vts-bench-lightdark-learned PRIVATE VTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
