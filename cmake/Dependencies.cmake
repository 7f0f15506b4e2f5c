# Finds mdpo's dependencies (all Debian bookworm packages) and stops with a message that names
# the missing package and the command that installs it.

macro(mdpo_require package debian_package)
  find_package(${package} ${ARGN} CONFIG QUIET)
  if(NOT ${package}_FOUND)
    message(FATAL_ERROR
      "mdpo: ${package} not found (Debian package ${debian_package}). "
      "Install it with: scripts/install-deps  (or: apt-get install ${debian_package})")
  endif()
  message(STATUS "mdpo: found ${package} ${${package}_VERSION}")
endmacro()

mdpo_require(Eigen3 libeigen3-dev 3.4)
find_package(OpenMP REQUIRED)  # part of g++ (libgomp)
mdpo_require(mujoco libmujoco-dev)
# libxsmm (libxsmm-dev): JIT float GEMM kernels for the products (autodiff/gemm.hpp). Without it
# every product is Eigen's.
find_library(MDPO_XSMM_LIB NAMES libxsmm.a xsmm)
find_library(MDPO_XSMM_NOBLAS_LIB NAMES libxsmmnoblas.a xsmmnoblas)
find_path(MDPO_XSMM_INCLUDE libxsmm.h)
if(MDPO_XSMM_LIB AND MDPO_XSMM_NOBLAS_LIB AND MDPO_XSMM_INCLUDE)
  set(MDPO_HAVE_LIBXSMM ON)
  message(STATUS "mdpo: found libxsmm ${MDPO_XSMM_LIB}")
else()
  set(MDPO_HAVE_LIBXSMM OFF)
  message(WARNING "mdpo: libxsmm not found (Debian package libxsmm-dev): products use Eigen only")
endif()
mdpo_require(nlohmann_json nlohmann-json3-dev 3.11)
# EGL (libegl-dev): the GL context of offscreen rendering (mujoco_env/render.hpp). Without it
# mdpo builds, and asking for a video says what to install.
find_package(OpenGL COMPONENTS EGL QUIET)
if(OpenGL_EGL_FOUND)
  set(MDPO_HAVE_EGL ON)
  message(STATUS "mdpo: found EGL ${OPENGL_egl_LIBRARY}")
else()
  set(MDPO_HAVE_EGL OFF)
  message(WARNING "mdpo: EGL not found (Debian package libegl-dev): no videos")
endif()
if(MDPO_BUILD_TESTS)
  mdpo_require(doctest doctest-dev)
endif()
if(MDPO_BUILD_BENCH)
  mdpo_require(benchmark libbenchmark-dev)
endif()
