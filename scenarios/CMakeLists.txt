# The scenario API: spaces, parameter tables, the registry, batched stepping. No LibTorch.
add_library(infobot_scenarios STATIC
  params.cpp
  random_policy.cpp
  scenario.cpp
  space.cpp
  vector_env.cpp
)
target_link_libraries(infobot_scenarios PUBLIC infobot_core)
