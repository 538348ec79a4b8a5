# bench/: the Google Benchmark binaries (speed is measured here, never asserted in tests).
find_package(benchmark REQUIRED)

# vts_add_bench(<name> <source> LIBS ...): one benchmark binary; VTS_SOURCE_DIR finds models/.
function(vts_add_bench name source)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} vts_warnings benchmark::benchmark
                        benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE VTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

vts_add_bench(vts-bench-core core_bench.cc LIBS vts_core)
vts_add_bench(vts-bench-lightdark lightdark_bench.cc LIBS vts_core)
vts_add_bench(vts-bench-learned learned_bench.cc LIBS vts_models vts_quick_eval)
vts_add_bench(vts-bench-lightdark-learned lightdark_learned_bench.cc LIBS vts_models)
if(TARGET vts_training)
  vts_add_bench(vts-bench-train learned_train_bench.cc LIBS vts_training)
  target_compile_options(vts-bench-train PRIVATE -Wno-pedantic)
endif()

# vts-bench-kernels: our MLP kernels against the core's peak, oneDNN and libxsmm. Built only where
# libdnnl-dev and libxsmm-dev are installed (the kernels themselves need neither).
find_package(dnnl CONFIG QUIET)
find_package(OpenMP QUIET)
find_library(LIBXSMM_LIBRARY NAMES libxsmm.a xsmm)
find_library(LIBXSMM_NOBLAS_LIBRARY NAMES libxsmmnoblas.a xsmmnoblas)
if(dnnl_FOUND AND OpenMP_CXX_FOUND AND LIBXSMM_LIBRARY AND LIBXSMM_NOBLAS_LIBRARY)
  # libxsmm wants a BLAS for the shapes it does not JIT; libxsmmnoblas stubs it out.
  vts_add_bench(vts-bench-kernels mlp_kernels_bench.cc LIBS vts_models DNNL::dnnl
                ${LIBXSMM_LIBRARY} ${LIBXSMM_NOBLAS_LIBRARY} ${CMAKE_DL_LIBS} OpenMP::OpenMP_CXX)
else()
  message(STATUS "oneDNN, libxsmm or OpenMP not found: vts-bench-kernels is not built")
endif()
