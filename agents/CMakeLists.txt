# agents/: the learning core. Four libraries:
#   infobot_agent_options    the agent configuration and the algorithm registry (no LibTorch: the
#                            experiment loader validates an agent block without a torch header)
#   infobot_algorithm_specs  each algorithm's parameter table and registration (*_spec.cpp; no
#                            LibTorch; linked whole, infobot_link_registries)
#   infobot_agents           LibTorch: networks, kernels, the trainer base, checkpoints, bonuses,
#                            evaluation. Its precompiled header agents/pch.h is built once here and
#                            reused by every other LibTorch target (REUSE_FROM)
#   infobot_algorithms       one file per algorithm, each registering its trainer (linked whole,
#                            infobot_link_trainers)
add_library(infobot_agent_options STATIC options.cpp algorithm.cpp)
target_link_libraries(infobot_agent_options PUBLIC infobot_scenarios)

infobot_registry_library(infobot_algorithm_specs
  a2c_spec.cpp
  ppo_spec.cpp
  reinforce_spec.cpp
  random_spec.cpp
)
target_link_libraries(infobot_algorithm_specs PUBLIC infobot_agent_options)

add_library(infobot_agents STATIC
  bottleneck.cpp
  distributions.cpp
  policy.cpp
  kernels/dense.cpp
  kernels/workspace.cpp
  env_tensors.cpp
  agent.cpp
  trainer.cpp
  checkpoint.cpp
  trainer_registry.cpp
  explore/visit_counts.cpp
  explore/count.cpp
  explore/infobot.cpp
  threads.cpp
  goal_provider.cpp
  evaluate.cpp
)
target_link_libraries(infobot_agents PUBLIC infobot_scenarios infobot_agent_options ${TORCH_LIBRARIES})
target_include_directories(infobot_agents SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
target_compile_options(infobot_agents PUBLIC ${TORCH_CXX_FLAGS})
target_precompile_headers(infobot_agents PRIVATE pch.h)
# kernels/ (no LibTorch): the system BLAS's cblas_sgemm (libblas.so.3, the runtime library
# LibTorch itself links; OpenBLAS once libopenblas0-pthread is installed).
set_source_files_properties(kernels/dense.cpp kernels/workspace.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
# -fno-trapping-math and -fno-math-errno let the compiler vectorise the kernels' element-wise loops
# (tanh and sqrt among them); neither FP traps nor errno are read.
set_source_files_properties(kernels/dense.cpp kernels/workspace.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-trapping-math;-fno-math-errno")
find_library(INFOBOT_BLAS3 NAMES libblas.so.3 REQUIRED)
target_link_libraries(infobot_agents PRIVATE ${INFOBOT_BLAS3})

infobot_trainer_library(infobot_algorithms
  a2c.cpp
  a2c_kernels.cpp
  a2c_autograd.cpp
  ppo.cpp
  reinforce.cpp
  random.cpp
)
target_link_libraries(infobot_algorithms PUBLIC infobot_agents)
target_precompile_headers(infobot_algorithms REUSE_FROM infobot_agents)
