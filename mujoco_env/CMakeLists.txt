# The models are embedded in the library: mujoco_env/models/*.xml becomes a generated source
# (a change to a model file re-runs CMake).
set(MDPO_MODELS walker2d.xml hopper.xml inverted_pendulum.xml half_cheetah.xml ant.xml humanoid.xml
  swimmer.xml inverted_double_pendulum.xml reacher.xml)
set(embedded "#include \"mujoco_env/embedded_models.hpp\"\n\nnamespace mdpo::env {\n\n")
string(APPEND embedded "const std::vector<EmbeddedModel>& embedded_models() {\n")
string(APPEND embedded "  static const std::vector<EmbeddedModel> models = {\n")
foreach(model ${MDPO_MODELS})
  set(path ${CMAKE_CURRENT_SOURCE_DIR}/models/${model})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${path})
  file(READ ${path} xml)
  string(APPEND embedded "      {\"${model}\", R\"mdpo_xml(${xml})mdpo_xml\"},\n")
endforeach()
string(APPEND embedded "  };\n  return models;\n}\n\n}  // namespace mdpo::env\n")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_models.cpp CONTENT "${embedded}")

mdpo_add_library(env env
  env.cpp
  mujoco_base.cpp
  walker2d.cpp
  hopper.cpp
  inverted_pendulum.cpp
  half_cheetah.cpp
  ant.cpp
  humanoid.cpp
  swimmer.cpp
  inverted_double_pendulum.cpp
  reacher.cpp
  render.cpp
  video.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_models.cpp
)
target_link_libraries(mdpo_env PUBLIC mujoco::mujoco)
if(MDPO_HAVE_EGL)
  # By path, as libxsmm: an installed mdpo then needs no find_dependency for it.
  target_link_libraries(mdpo_env PRIVATE ${OPENGL_egl_LIBRARY})
  target_compile_definitions(mdpo_env PRIVATE MDPO_HAVE_EGL)
endif()
