# Grid scenarios. No LibTorch. Scenarios register themselves statically, so consumers link this
# library whole (see infobot_link_scenarios in scenarios/runner/CMakeLists.txt).
add_library(infobot_gridworld STATIC
  tmaze.cpp
)
target_link_libraries(infobot_gridworld PUBLIC infobot_scenarios)
