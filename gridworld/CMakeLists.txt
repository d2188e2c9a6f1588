# Grid scenarios: the MiniGrid core and its levels, the MiniPacMan maze, the language puddle world,
# the tmaze. No LibTorch.
# Scenarios register themselves statically, so consumers link this library whole
# (infobot_link_registries, cmake/InfobotTargets.cmake).
infobot_scenario_library(infobot_gridworld
  minigrid.cpp
  grid_env.cpp
  multiroom.cpp
  findobj.cpp
  ascii.cpp
  pacman.cpp
  puddle_world.cpp
  puddle.cpp
  tmaze.cpp
)
target_link_libraries(infobot_gridworld PUBLIC infobot_scenarios infobot_render)
