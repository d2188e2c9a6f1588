# agents/: the learning core. Five libraries:
#   infobot_kernels          the raw-buffer kernels (kernels/: dense layers, the cnn body, the A2C workspace, the
#                            matmul backends; no LibTorch)
#   infobot_agent_options    the agent configuration and the algorithm registry (no LibTorch: the
#                            experiment loader validates an agent block without a torch header)
#   infobot_algorithm_specs  each algorithm's parameter table and registration (*_spec.cpp; no
#                            LibTorch; linked whole, infobot_link_registries)
#   infobot_agents           LibTorch: networks, kernels, the trainer base, checkpoints, bonuses,
#                            evaluation. Its precompiled header agents/pch.h is built once here and
#                            reused by every other LibTorch target (REUSE_FROM)
#   infobot_algorithms       one file per algorithm, each registering its trainer (linked whole,
#                            infobot_link_trainers)
# kernels/ (no LibTorch). The matmul backends (kernels/gemm.h): libxsmm (static, Debian's
# libxsmm-dev), the system BLAS (libblas.so.3, the runtime library LibTorch itself links; OpenBLAS
# once libopenblas0-pthread is installed), Eigen, and BLIS, which gemm.cpp loads with dlopen
# (RTLD_LOCAL) so that its BLAS names never serve LibTorch's calls: only blis.h is needed here.
find_library(INFOBOT_BLAS3 NAMES libblas.so.3 REQUIRED)
find_path(INFOBOT_BLIS_INCLUDE blis.h)
find_library(INFOBOT_XSMM NAMES libxsmm.a xsmm)
find_path(INFOBOT_XSMM_INCLUDE libxsmm.h)
if(NOT INFOBOT_BLIS_INCLUDE OR NOT INFOBOT_XSMM OR NOT INFOBOT_XSMM_INCLUDE)
  message(FATAL_ERROR "infobot: BLIS or libxsmm not found; install the Debian packages 'libblis-dev' and "
                      "'libxsmm-dev' (scripts/setup installs everything missing)")
endif()
add_library(infobot_kernels STATIC kernels/dense.cpp kernels/conv.cpp kernels/workspace.cpp kernels/gemm.cpp)
target_include_directories(infobot_kernels SYSTEM PRIVATE ${INFOBOT_BLIS_INCLUDE} ${INFOBOT_XSMM_INCLUDE})
target_link_libraries(infobot_kernels PUBLIC infobot_flags PRIVATE Eigen3::Eigen ${INFOBOT_XSMM} ${INFOBOT_BLAS3}
                      ${CMAKE_DL_LIBS} pthread rt m)
# -fno-trapping-math and -fno-math-errno let the compiler vectorise the kernels' element-wise loops
# (tanh and sqrt among them); neither FP traps nor errno are read.
target_compile_options(infobot_kernels PRIVATE -fno-trapping-math -fno-math-errno)

add_library(infobot_agent_options STATIC options.cpp algorithm.cpp explore/bonus_specs.cpp)
target_link_libraries(infobot_agent_options PUBLIC infobot_scenarios)

infobot_registry_library(infobot_algorithm_specs
  a2c_spec.cpp
  ppo_spec.cpp
  sac_spec.cpp
  reinforce_spec.cpp
  random_spec.cpp
)
target_link_libraries(infobot_algorithm_specs PUBLIC infobot_agent_options)

add_library(infobot_agents STATIC
  bottleneck.cpp
  distributions.cpp
  instruction.cpp
  policy.cpp
  env_tensors.cpp
  agent.cpp
  trainer.cpp
  checkpoint.cpp
  trainer_registry.cpp
  explore/visit_counts.cpp
  explore/infobot.cpp
  explore/icm.cpp
  explore/rnd.cpp
  explore/vime.cpp
  explore/bonus_nets.cpp
  explore/make_bonus.cpp
  threads.cpp
  goal_provider.cpp
  evaluate.cpp
  flat_params.cpp
  running_norm.cpp
  replay.cpp
  sac_networks.cpp
)
target_link_libraries(infobot_agents PUBLIC infobot_scenarios infobot_agent_options infobot_kernels ${TORCH_LIBRARIES})
target_include_directories(infobot_agents SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
target_compile_options(infobot_agents PUBLIC ${TORCH_CXX_FLAGS})
target_precompile_headers(infobot_agents PRIVATE pch.h)

infobot_trainer_library(infobot_algorithms
  a2c.cpp
  a2c_kernels.cpp
  a2c_autograd.cpp
  ppo.cpp
  reinforce.cpp
  random.cpp
  sac.cpp
  sac_state.cpp
)
target_link_libraries(infobot_algorithms PUBLIC infobot_agents)
target_precompile_headers(infobot_algorithms REUSE_FROM infobot_agents)
