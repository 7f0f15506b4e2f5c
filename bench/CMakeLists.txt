add_executable(bench_autodiff bench_autodiff.cpp)
target_link_libraries(bench_autodiff PRIVATE mdpo::autodiff benchmark::benchmark)

add_executable(bench_env bench_env.cpp)
target_link_libraries(bench_env PRIVATE mdpo::env benchmark::benchmark)

add_executable(bench_update bench_update.cpp)
target_link_libraries(bench_update PRIVATE mdpo::rl benchmark::benchmark)

# Every product of an update in each GEMM library Debian has (oneDNN, libxsmm linked; OpenBLAS
# and BLIS dlopen'ed), next to the FMA peak. Built when oneDNN and libxsmm are installed.
# (Debian's dnnl-config.cmake demands OpenCL for its GPU runtime, so the library is found plainly.)
find_library(DNNL_LIB dnnl)
find_path(DNNL_INCLUDE dnnl.hpp)
find_library(XSMM_LIB xsmm)
find_library(XSMM_NOBLAS_LIB xsmmnoblas)
if(DNNL_LIB AND DNNL_INCLUDE AND XSMM_LIB AND XSMM_NOBLAS_LIB)
  add_executable(bench_gemm bench_gemm.cpp)
  target_include_directories(bench_gemm PRIVATE ${DNNL_INCLUDE})
  target_link_libraries(bench_gemm PRIVATE mdpo::autodiff ${DNNL_LIB} ${XSMM_LIB} ${XSMM_NOBLAS_LIB}
    ${CMAKE_DL_LIBS} OpenMP::OpenMP_CXX pthread m)
endif()

# bf16's numerical error in a SAC update on a run's checkpoint (not a timing).
add_executable(bf16_error bf16_error.cpp)
target_link_libraries(bf16_error PRIVATE mdpo::rl)

# How far the policy moves in its next gradient steps from a run's checkpoint (not a timing).
add_executable(policy_step policy_step.cpp)
target_link_libraries(policy_step PRIVATE mdpo::rl)
