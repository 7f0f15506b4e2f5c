mdpo_add_library(autodiff autodiff
  arena.cpp
  tape.cpp
  ops_linear.cpp
  ops_binary.cpp
  ops_unary.cpp
  ops_shape.cpp
  ops_reduce.cpp
  ops_dist.cpp
  gradcheck.cpp
  threads.cpp
  gemm.cpp
  gemm_pack.cpp
)
# OpenMP runs the threads of ad::set_threads: large products split by columns, linear_pair
# layers one per thread. One thread by default.
target_link_libraries(mdpo_autodiff PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
if(MDPO_HAVE_LIBXSMM)
  target_compile_definitions(mdpo_autodiff PRIVATE MDPO_HAVE_LIBXSMM)
  target_include_directories(mdpo_autodiff PRIVATE ${MDPO_XSMM_INCLUDE})
  target_link_libraries(mdpo_autodiff PUBLIC ${MDPO_XSMM_LIB} ${MDPO_XSMM_NOBLAS_LIB} ${CMAKE_DL_LIBS})
endif()
# gemm_pack.cpp's AVX-512 code (function target attributes, in every build) meets the same GCC 12
# false warning inside its intrinsics as a native build (top-level CMakeLists.txt, bug 105593).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set_source_files_properties(gemm_pack.cpp PROPERTIES
    COMPILE_OPTIONS "-Wno-uninitialized;-Wno-maybe-uninitialized")
endif()
# Eigen takes its matrix-product packing buffers from the stack up to this size (bytes), from
# the heap above it. 1 MiB covers every product at mdpo's sizes; see tensor.hpp.
target_compile_definitions(mdpo_autodiff PUBLIC EIGEN_STACK_ALLOCATION_LIMIT=1048576)
if(MDPO_NATIVE)
  # Code that includes these headers must be built for the same instruction set: Eigen's
  # alignment assumptions differ between SSE and AVX-512 builds.
  target_compile_options(mdpo_autodiff PUBLIC -march=native)
endif()
