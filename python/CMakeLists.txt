# The Python module mdpo (issue 32): the C++ half _mdpo (pybind11) and the pure-Python package
# python/mdpo/, assembled in <build>/python/mdpo so that PYTHONPATH=<build>/python imports it
# from the build tree, and installed where Debian's python3 looks (MDPO_PYTHON_INSTALL_DIR).
pybind11_add_module(_mdpo bindings.cpp object_env.cpp)
target_link_libraries(_mdpo PRIVATE mdpo::rl mdpo::env)
set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/mdpo)
set_target_properties(_mdpo PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mdpo/*.py)
foreach(f ${package_files})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${package_dir}/${name} COPYONLY)
endforeach()

set(MDPO_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "where the mdpo package is installed, under the prefix (Debian's python3 reads /usr/lib/python3/dist-packages)")
install(TARGETS _mdpo LIBRARY DESTINATION ${MDPO_PYTHON_INSTALL_DIR}/mdpo)
install(FILES ${package_files} DESTINATION ${MDPO_PYTHON_INSTALL_DIR}/mdpo)
