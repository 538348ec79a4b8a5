# vts-bench-kernels: our MLP kernels against the core's peak, oneDNN and libxsmm (included from
# bench/CMakeLists.txt). Built only where libdnnl-dev and libxsmm-dev are installed.
find_package(dnnl CONFIG QUIET)
find_package(OpenMP QUIET)
find_library(LIBXSMM_LIBRARY NAMES libxsmm.a xsmm)
find_library(LIBXSMM_NOBLAS_LIBRARY NAMES libxsmmnoblas.a xsmmnoblas)
if(dnnl_FOUND AND OpenMP_CXX_FOUND AND LIBXSMM_LIBRARY AND LIBXSMM_NOBLAS_LIBRARY)
  add_executable(vts-bench-kernels ${CMAKE_CURRENT_LIST_DIR}/mlp_kernels_bench.cc)
  # libxsmm wants a BLAS for the shapes it does not JIT; libxsmmnoblas stubs it out.
  target_link_libraries(vts-bench-kernels PRIVATE vts_models vts_warnings DNNL::dnnl
    ${LIBXSMM_LIBRARY} ${LIBXSMM_NOBLAS_LIBRARY} ${CMAKE_DL_LIBS} OpenMP::OpenMP_CXX
    benchmark::benchmark benchmark::benchmark_main)
else()
  message(STATUS "oneDNN, libxsmm or OpenMP not found: vts-bench-kernels is not built")
endif()
