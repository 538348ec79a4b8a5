# Light-Dark benchmarks: rendering one 32x32 observation (clean, and with the dark-region noise).
find_package(benchmark REQUIRED)
add_executable(vts-bench-lightdark ${CMAKE_CURRENT_LIST_DIR}/lightdark_bench.cc)
target_link_libraries(vts-bench-lightdark PRIVATE vts_core vts_warnings benchmark::benchmark_main)
