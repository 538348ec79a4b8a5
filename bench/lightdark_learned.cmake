# Learned Light-Dark model benchmarks (include from bench/CMakeLists.txt after lightdark.cmake).
find_package(benchmark REQUIRED)
add_executable(lightdark_learned_bench ${CMAKE_CURRENT_LIST_DIR}/lightdark_learned_bench.cc)
target_link_libraries(lightdark_learned_bench PRIVATE vts_models vts_core vts_warnings benchmark::benchmark_main)
target_compile_definitions(lightdark_learned_bench PRIVATE VTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
