# The experiment loader, the runner and the `infobot` command line.

# No LibTorch: loading and validating experiments, run folders, reports, the launcher, rendering.
add_library(infobot_runner STATIC
  catalogue.cpp
  experiment.cpp
  plan.cpp
  sweep.cpp
  render_run.cpp
  heatmap.cpp
  run_files.cpp
  tensorboard.cpp
  report.cpp
  compare.cpp
  launcher.cpp
  process.cpp
)
target_link_libraries(infobot_runner PUBLIC infobot_scenarios infobot_render infobot_agent_options)

# LibTorch: a run's agent, its metrics columns, the run loop, and the commands that play checkpoints.
add_library(infobot_train STATIC
  run_agent.cpp
  run_metrics.cpp
  train_run.cpp
  checkpoint_tools.cpp
)
target_link_libraries(infobot_train PUBLIC infobot_runner infobot_agents infobot_comm)
target_precompile_headers(infobot_train REUSE_FROM infobot_agents)

add_executable(infobot main.cpp)
target_link_libraries(infobot PRIVATE infobot_train CLI11::CLI11)
target_compile_definitions(infobot PRIVATE INFOBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(infobot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
infobot_link_registries(infobot)
infobot_link_trainers(infobot)
