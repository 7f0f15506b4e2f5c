include(${doctest_DIR}/doctest.cmake)  # doctest_discover_tests

# One CTest test per doctest case. A case whose name the filter cannot match would run nothing
# and pass; this makes such a test fail instead.
function(mdpo_discover_tests target)
  doctest_discover_tests(${target} PROPERTIES FAIL_REGULAR_EXPRESSION "test cases: +0 [|]")
endfunction()

add_executable(autodiff_tests
  main.cpp
  autodiff/test_ops_binary.cpp
  autodiff/test_ops_unary.cpp
  autodiff/test_ops_other.cpp
  autodiff/test_linear_pair.cpp
  autodiff/test_tape.cpp
  autodiff/test_gradcheck.cpp
  autodiff/test_float.cpp
  autodiff/test_gemm.cpp
  autodiff/test_gemm_pack.cpp
)
target_link_libraries(autodiff_tests PRIVATE mdpo::autodiff doctest::doctest)
if(MDPO_HAVE_LIBXSMM)
  target_compile_definitions(autodiff_tests PRIVATE MDPO_TEST_EXPECT_LIBXSMM)
endif()
mdpo_discover_tests(autodiff_tests)

add_executable(nn_tests
  main.cpp
  nn/test_random.cpp
  nn/test_layers.cpp
  nn/test_adam.cpp
  nn/test_archive.cpp
)
target_link_libraries(nn_tests PRIVATE mdpo::nn doctest::doctest)
mdpo_discover_tests(nn_tests)

add_executable(rl_tests
  main.cpp
  rl/test_policy.cpp
  rl/test_losses.cpp
  rl/test_loss_properties.cpp
  rl/test_expected_l2.cpp
  rl/test_step_bound.cpp
  rl/test_config.cpp
  rl/test_replay.cpp
  rl/test_train.cpp
  rl/test_train_resume.cpp
  rl/test_learning.cpp
  rl/test_train_hooks.cpp
  rl/test_policy_file.cpp
)
target_link_libraries(rl_tests PRIVATE mdpo::rl doctest::doctest)
mdpo_discover_tests(rl_tests)
add_test(NAME "mdpo: bad input gets a one-line error and exit status 2"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rl/test_cli.sh $<TARGET_FILE:mdpo>)
add_test(NAME "policies: every shipped policy (examples/policies) returns what its table records"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rl/test_policies.sh $<TARGET_FILE:mdpo>)
add_test(NAME "policies: scripts/ship-policy adds or replaces a shipped policy and its table row"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rl/test_ship_policy.sh $<TARGET_FILE:mdpo>)
add_test(NAME "mdpo: config.json's git_commit is the build's (read at build time, -dirty where edited)"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rl/test_git_commit.sh $<TARGET_FILE:mdpo>
          ${PROJECT_BINARY_DIR}/rl/generated/mdpo_git_commit.hpp)
add_test(NAME "mdpo: one writer per run folder (a second train beside a live run exits 2)"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rl/test_lock.sh $<TARGET_FILE:mdpo>)
add_test(NAME "robustness: kills, signals, damaged and crafted files, bad input (scripts/robustness --quick)"
  COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/robustness --quick --mdpo $<TARGET_FILE:mdpo>)
add_test(NAME "mdpo: starts the best variant for this CPU found beside it (x86-64-v4, v3)"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rl/test_dispatch.sh $<TARGET_FILE:mdpo>)
add_test(NAME "video: mdpo eval --video of every task, --gif, --frame; --capture-video changes no number"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rl/test_video.sh $<TARGET_FILE:mdpo>
          ${CMAKE_CURRENT_BINARY_DIR}/video_test)
add_test(NAME "train: resumed after SIGKILL or SIGINT, a run writes the same CSVs"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rl/test_resume.sh $<TARGET_FILE:mdpo>
          ${CMAKE_CURRENT_BINARY_DIR}/resume_test)

add_executable(env_tests
  main.cpp
  mujoco_env/test_models.cpp
  mujoco_env/model_dump.cpp
  mujoco_env/test_envs.cpp
  mujoco_env/test_envs_more.cpp
  mujoco_env/test_render.cpp
)
target_link_libraries(env_tests PRIVATE mdpo::env doctest::doctest)
target_compile_definitions(env_tests PRIVATE
  MDPO_TEST_REFERENCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/mujoco_env/reference")
mdpo_discover_tests(env_tests)

# Counts heap allocations by replacing operator new and malloc in its own binary. The
# sanitizers replace them too, so this test is built without them.
if(NOT MDPO_SANITIZE)
  add_executable(alloc_tests test_no_alloc.cpp)
  target_link_libraries(alloc_tests PRIVATE mdpo::rl doctest::doctest)
  mdpo_discover_tests(alloc_tests)

  # Installs the libraries into a temporary prefix and builds examples/custom_loss against it.
  add_test(NAME "install: examples/custom_loss builds against the installed package"
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh
            ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_test)
endif()

# Sweeps: the local runner (stop, resume, aggregate) and the Slurm runner on a real local cluster
# (.ci/run starts it; skipped without one outside CI).
add_test(NAME "sweep: a stopped local sweep resumes, keeps finished runs, and aggregates"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/test_local.sh $<TARGET_FILE:mdpo>
          ${CMAKE_CURRENT_BINARY_DIR}/sweep_local)
add_test(NAME "sweep: first orders the local runner's runs within a seed"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/test_first.sh $<TARGET_FILE:mdpo>
          ${CMAKE_CURRENT_BINARY_DIR}/sweep_first)
add_test(NAME "sweep: --until pauses every run at a step, the next stage takes them to the end"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/test_stages.sh $<TARGET_FILE:mdpo>
          ${CMAKE_CURRENT_BINARY_DIR}/sweep_stages)
add_test(NAME "sweep: a run failed with exit status 2 is settled, retried only with --retry-failed"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/test_failed.sh $<TARGET_FILE:mdpo>
          ${CMAKE_CURRENT_BINARY_DIR}/sweep_failed)
add_test(NAME "sweep: one runner per sweep folder; a copied line is not run twice; status only reads"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/test_one_runner.sh $<TARGET_FILE:mdpo>
          ${CMAKE_CURRENT_BINARY_DIR}/sweep_one_runner)
add_test(NAME "sweep: scripts/experiment starts, pauses, stops, resumes, aggregates and restores an experiment"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/test_experiment.sh $<TARGET_FILE:mdpo>
          ${CMAKE_CURRENT_BINARY_DIR}/sweep_experiment)
add_test(NAME "sweep: experiment aggregate: an include at a commit copies the runs as committed then; a failed step changes no file"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/test_include.sh
          ${CMAKE_CURRENT_BINARY_DIR}/sweep_include)
set_tests_properties("sweep: experiment aggregate: an include at a commit copies the runs as committed then; a failed step changes no file"
  PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME "sweep: restore takes runs finished elsewhere as finished, the rest run from step 0"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/test_restore.sh $<TARGET_FILE:mdpo>
          ${CMAKE_CURRENT_BINARY_DIR}/sweep_restore)
add_test(NAME "sweep: aggregate's final return and wall time count the runs that reached the end"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/test_aggregate.sh
          ${CMAKE_CURRENT_BINARY_DIR}/sweep_aggregate)
add_test(NAME "scripts/plot-run: a run's learning curve; a folder without one gets one line"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/test_plot_run.sh)
add_test(NAME "sweep: the benchmark's task x algorithm table beside the published SACs (table.py)"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/test_benchmark_table.sh
          ${CMAKE_CURRENT_BINARY_DIR}/benchmark_table)
add_test(NAME "sweep: the bf16 learning check's table (examples/results/bf16/summary.py)"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/test_bf16_summary.sh
          ${CMAKE_CURRENT_BINARY_DIR}/bf16_summary)
add_test(NAME "sweep: a Slurm job array finishes, a stopped run resumes on resubmission"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/test_slurm.sh $<TARGET_FILE:mdpo>
          ${CMAKE_CURRENT_BINARY_DIR}/sweep_slurm)
set_tests_properties("sweep: a Slurm job array finishes, a stopped run resumes on resubmission"
  PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)

# The Python module's tests (python/tests, pytest), on the module as built here.
if(MDPO_PYTHON)
  set(name "python: import mdpo; envs with Gymnasium's API, Agent.learn writes mdpo train's run folder")
  add_test(NAME "${name}"
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties("${name}" PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MDPO_BIN=$<TARGET_FILE:mdpo>;MDPO_BUILD=${PROJECT_BINARY_DIR}")
endif()
