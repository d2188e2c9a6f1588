# The experiment loader, the runner and the `infobot` command line.

# Scenario libraries register their scenarios from static initialisers; link them whole so the
# linker keeps those objects even though nothing references them by name.
set(INFOBOT_SCENARIO_LIBS infobot_gridworld infobot_particles CACHE INTERNAL "")
function(infobot_link_scenarios target)
  foreach(lib ${INFOBOT_SCENARIO_LIBS})
    target_link_libraries(${target} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,${lib}>")
  endforeach()
endfunction()

add_library(infobot_runner STATIC
  experiment.cpp
  random_policy.cpp
  random_run.cpp
  render_run.cpp
)
target_link_libraries(infobot_runner PUBLIC infobot_scenarios infobot_render)

add_executable(infobot main.cpp)
target_link_libraries(infobot PRIVATE infobot_runner CLI11::CLI11)
set_target_properties(infobot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
infobot_link_scenarios(infobot)
