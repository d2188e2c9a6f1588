# Catch2 v2 tests, one folder per code folder. Each test case is its own CTest test.
include(${Catch2_DIR}/Catch.cmake)

add_library(infobot_catch_main OBJECT main.cpp)
target_link_libraries(infobot_catch_main PUBLIC Catch2::Catch2 infobot_flags)
# Catch2's own main trips GCC 12's -Wmaybe-uninitialized inside <regex> under ASan; it is not our code.
target_compile_options(infobot_catch_main PRIVATE -Wno-error=maybe-uninitialized)

# Environment and API tests: no LibTorch, quick to build.
add_executable(infobot_core_tests
  alloc_counter.cpp
  core/error_test.cpp
  core/files_test.cpp
  core/json_reader_test.cpp
  core/zip_check_test.cpp
  scenarios/params_test.cpp
  scenarios/vector_env_test.cpp
  scenarios/conformance_test.cpp
  runner/experiment_test.cpp
  runner/report_test.cpp
  runner/report_html_test.cpp
  runner/replay_test.cpp
  runner/sweep_test.cpp
  runner/compare_test.cpp
  runner/tensorboard_test.cpp
  gridworld/tmaze_test.cpp
  gridworld/minigrid_test.cpp
  gridworld/generators_test.cpp
  gridworld/puddle_test.cpp
  particles/world_test.cpp
  particles/reference_test.cpp
  particles/mordatch_test.cpp
  control/control_test.cpp
  atari/minatar_test.cpp
  atari/breakout_test.cpp
  atari/freeway_test.cpp
  atari/asterix_test.cpp
  atari/seaquest_test.cpp
  atari/space_invaders_test.cpp
  atari/pong_test.cpp
  atari/qbert_test.cpp
  render/canvas_test.cpp
)
target_link_libraries(infobot_core_tests PRIVATE infobot_catch_main infobot_runner infobot_flags Catch2::Catch2)
infobot_link_registries(infobot_core_tests)
catch_discover_tests(infobot_core_tests TEST_PREFIX "core:" PROPERTIES LABELS "core")

# LibTorch tests reuse the agents library's precompiled header.
add_executable(infobot_agents_tests
  agents/main.cpp
  agents/bottleneck_test.cpp
  agents/a2c_test.cpp
  agents/instruction_test.cpp
  agents/ppo_test.cpp
  agents/reinforce_test.cpp
  agents/decision_state_test.cpp
  agents/trainer_test.cpp
  agents/bonus_test.cpp
  agents/checkpoint_test.cpp
  agents/algorithm_test.cpp
  agents/goal_provider_test.cpp
  agents/sac_test.cpp
  agents/a2c_kernels_test.cpp
  agents/kernels/conv_test.cpp
  agents/kernels/dense_test.cpp
  agents/kernels/gemm_test.cpp
  agents/kernels/workspace_test.cpp
  comm/gate_test.cpp
  comm/losses_test.cpp
  comm/grounding_test.cpp
  comm/comm_learning_test.cpp
)
target_link_libraries(infobot_agents_tests PRIVATE infobot_agents infobot_comm infobot_flags Catch2::Catch2)
target_precompile_headers(infobot_agents_tests REUSE_FROM infobot_agents)
# The LibTorch tests' own main includes Catch2's runner too: the same GCC 12 false positive.
set_source_files_properties(agents/main.cpp PROPERTIES COMPILE_OPTIONS -Wno-error=maybe-uninitialized)
infobot_link_registries(infobot_agents_tests)
infobot_link_trainers(infobot_agents_tests)
catch_discover_tests(infobot_agents_tests TEST_PREFIX "agents:" PROPERTIES LABELS "agents")

# The command line, exit codes and messages, through the real binary.
add_test(NAME cli:smoke COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:infobot>
                                     ${PROJECT_SOURCE_DIR})
set_tests_properties(cli:smoke PROPERTIES LABELS "cli")
# `infobot run` end to end: folders, report, resume after SIGKILL and SIGINT, eval, faults.
add_test(NAME cli:run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_test.sh $<TARGET_FILE:infobot>
                                   ${PROJECT_SOURCE_DIR})
set_tests_properties(cli:run PROPERTIES LABELS "cli" TIMEOUT 600)

# docs/scenarios.md is generated from the parameter tables; stale is a failure.
# The README's quick check run to the end, its table compared with the README's (digit for digit on
# the documented kernels).
add_test(NAME cli:quick-check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/quick_check_test.sh $<TARGET_FILE:infobot>
                                           ${PROJECT_SOURCE_DIR} "${CMAKE_BUILD_TYPE}")
set_tests_properties(cli:quick-check PROPERTIES LABELS "cli" TIMEOUT 600)

# `infobot replay` per scenario family and report.html, opened in headless Chromium.
add_test(NAME cli:replay COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/replay_test.sh $<TARGET_FILE:infobot>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(cli:replay PROPERTIES LABELS "cli" TIMEOUT 600)

add_test(NAME cli:docs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/docs_test.sh $<TARGET_FILE:infobot>
                                    ${PROJECT_SOURCE_DIR})
set_tests_properties(cli:docs PROPERTIES LABELS "cli")

# docs/performance.md's tables are the benchmark data files' (bench/results/*.csv), word for word.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_FOUND)
  add_test(NAME cli:perf-docs COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/bench_tables --check
                                      ${PROJECT_SOURCE_DIR}/docs/performance.md)
  set_tests_properties(cli:perf-docs PROPERTIES LABELS "cli")
endif()

# The layering (DESIGN.md): no folder includes a higher one; no LibTorch below agents/.
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P
                               ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake)
set_tests_properties(layering PROPERTIES LABELS "core")
