# Communication (LibTorch): the listener gate, the communication losses and the grounding
# statistics. Reuses the agents precompiled header.
add_library(infobot_comm STATIC gate.cpp losses.cpp grounding.cpp)
target_link_libraries(infobot_comm PUBLIC infobot_agents)
target_precompile_headers(infobot_comm REUSE_FROM infobot_agents)
