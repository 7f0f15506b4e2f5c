# Fast by default on any x86-64. Eigen picks its kernels (SSE2, AVX2, AVX-512) at compile time,
# so a build without -march=native runs its elementwise ops and small products in SSE2, about
# 2.4x slower (bench/RESULTS.md). A default build therefore also builds the trainer for
# x86-64-v3 (AVX2, FMA) and x86-64-v4 (AVX-512), each a whole build of its own in the build tree
# (one instruction set per executable: mixing them in one binary would let the linker pick an
# AVX-512 copy of an inline Eigen function for an SSE2 caller), copied beside `mdpo` as
# mdpo-x86-64-v3 and mdpo-x86-64-v4. `mdpo` starts the best one the CPU runs (rl/main.cpp).
include(ExternalProject)

function(mdpo_add_isa_variants git_commit)
  foreach(level x86-64-v3 x86-64-v4)
    set(flags "-march=${level} -DMDPO_ISA_VARIANT")
    if(level STREQUAL "x86-64-v4" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU"
       AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      string(APPEND flags " -Wno-uninitialized -Wno-maybe-uninitialized")  # GCC bug 105593
    endif()
    ExternalProject_Add(mdpo_${level}
      SOURCE_DIR ${PROJECT_SOURCE_DIR}
      BINARY_DIR ${PROJECT_BINARY_DIR}/isa/${level}
      CMAKE_ARGS -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                 "-DCMAKE_CXX_FLAGS=${flags}" -DMDPO_ISA_VARIANTS=OFF -DMDPO_BUILD_TESTS=OFF
                 -DMDPO_PYTHON=OFF
                 -DMDPO_BUILD_BENCH=OFF -DMDPO_GIT_COMMIT=${git_commit}
      INSTALL_COMMAND ${CMAKE_COMMAND} -E copy_if_different <BINARY_DIR>/rl/mdpo
                      ${CMAKE_CURRENT_BINARY_DIR}/mdpo-${level}
      BUILD_ALWAYS ON  # its sources are this project's: let its own make decide what is stale
      EXCLUDE_FROM_ALL OFF)
    install(PROGRAMS ${CMAKE_CURRENT_BINARY_DIR}/mdpo-${level} DESTINATION bin)
  endforeach()
endfunction()
