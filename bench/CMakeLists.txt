find_package(benchmark REQUIRED)

add_executable(vts-bench-core core_bench.cc)
target_link_libraries(vts-bench-core PRIVATE vts_core vts_warnings benchmark::benchmark benchmark::benchmark_main)

include(${CMAKE_CURRENT_SOURCE_DIR}/learned.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/mlp_kernels.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/lightdark_learned.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/lightdark.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/service.cmake OPTIONAL)
