# The particle world (Box2D) and its scenarios. No LibTorch. Scenarios register themselves
# statically, so consumers link this library whole (infobot_link_registries).
infobot_scenario_library(infobot_particles
  world.cpp
  common.cpp
  reference.cpp
  speaker_listener.cpp
  mordatch.cpp
)
target_link_libraries(infobot_particles PUBLIC infobot_scenarios infobot_render box2d::box2d)
