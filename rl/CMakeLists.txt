mdpo_add_library(rl rl
  policy.cpp
  losses.cpp
  expected_l2.cpp
  replay_buffer.cpp
  sac.cpp
  mdpo.cpp
  config.cpp
  config_flags.cpp
  config_checks.cpp
  config_json.cpp
  run_files.cpp
  trainer.cpp
  trainer_checkpoint.cpp
  evaluate.cpp
  video.cpp
  counters.cpp
  env_state.cpp
)
target_link_libraries(mdpo_rl PUBLIC mdpo_nn mdpo_env PRIVATE nlohmann_json::nlohmann_json)

# The commit recorded in every run's config.json, read at every build (cmake/GitCommit.cmake).
# A copy of the source that is not a git checkout (a git archive, as a pinned sweep binary is
# built from) passes it with -DMDPO_GIT_COMMIT=<sha>.
set(MDPO_GIT_COMMIT "" CACHE STRING "commit to record when the source is not a git checkout")
set(git_commit_header ${CMAKE_CURRENT_BINARY_DIR}/generated/mdpo_git_commit.hpp)
add_custom_target(mdpo_git_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${git_commit_header}
          -DFALLBACK=${MDPO_GIT_COMMIT} -P ${PROJECT_SOURCE_DIR}/cmake/GitCommit.cmake
  BYPRODUCTS ${git_commit_header} VERBATIM)
add_dependencies(mdpo_rl mdpo_git_commit)
target_include_directories(mdpo_rl PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type)
set_source_files_properties(config_json.cpp PROPERTIES COMPILE_DEFINITIONS
  "MDPO_VERSION=\"${PROJECT_VERSION}\";MDPO_BUILD_FLAGS=\"${CMAKE_BUILD_TYPE} native=${MDPO_NATIVE} sanitize=${MDPO_SANITIZE} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type}}\"")

add_executable(mdpo main.cpp)
target_link_libraries(mdpo PRIVATE mdpo_rl)
install(TARGETS mdpo RUNTIME DESTINATION bin)

option(MDPO_ISA_VARIANTS "Without MDPO_NATIVE: also build mdpo for x86-64-v3 and -v4, started by mdpo on a CPU that runs them" ON)
if(MDPO_ISA_VARIANTS AND NOT MDPO_NATIVE AND NOT MDPO_SANITIZE AND NOT MDPO_FUZZ
   AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  include(${PROJECT_SOURCE_DIR}/cmake/IsaVariants.cmake)
  mdpo_add_isa_variants("${MDPO_GIT_COMMIT}")
endif()
