# The experiment loader, the runner and the `infobot` command line.

# The HTML pages (assets/*.html) compiled in as strings, so a written page needs no file beside the
# binary: assets/NAME.html becomes the symbol SYMBOL in a generated NAME_page.cpp.
function(infobot_embed_page name symbol out_var)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/assets/${name}.html)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${src} ${CMAKE_CURRENT_SOURCE_DIR}/assets/page.cpp.in)
  file(READ ${src} PAGE_TEXT)
  string(FIND "${PAGE_TEXT}" ")infobot_page" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${src} contains the raw-string delimiter )infobot_page")
  endif()
  set(PAGE_FILE ${name}.html)
  set(PAGE_SYMBOL ${symbol})
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/assets/page.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/${name}_page.cpp @ONLY)
  set(${out_var} ${CMAKE_CURRENT_BINARY_DIR}/${name}_page.cpp PARENT_SCOPE)
endfunction()
infobot_embed_page(replay kReplayPageTemplate replay_page)

# No LibTorch: loading and validating experiments, run folders, reports, the launcher, rendering.
add_library(infobot_runner STATIC
  replay.cpp
  ${replay_page}
  catalogue.cpp
  experiment.cpp
  plan.cpp
  sweep.cpp
  render_run.cpp
  heatmap.cpp
  run_files.cpp
  tensorboard.cpp
  report.cpp
  report_html.cpp
  compare.cpp
  efficiency.cpp
  launcher.cpp
  process.cpp
)
target_link_libraries(infobot_runner PUBLIC infobot_scenarios infobot_render infobot_agent_options)

# LibTorch: a run's agent, its metrics columns, the run loop, and the commands that play checkpoints.
add_library(infobot_train STATIC
  run_agent.cpp
  run_metrics.cpp
  train_run.cpp
  checkpoint_play.cpp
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
