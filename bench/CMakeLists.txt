# Benchmarks: separate executables, never timed tests. Their figures go into the README.
add_executable(infobot_bench_train train_bench.cpp)
target_link_libraries(infobot_bench_train PRIVATE infobot_agents)
target_precompile_headers(infobot_bench_train REUSE_FROM infobot_agents)
infobot_link_registries(infobot_bench_train)
infobot_link_trainers(infobot_bench_train)
set_target_properties(infobot_bench_train PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The particle world: no LibTorch. Reuses the tests' counting operator new to show zero allocations.
add_executable(infobot_bench_particles particles_bench.cpp ${PROJECT_SOURCE_DIR}/tests/alloc_counter.cpp)
target_link_libraries(infobot_bench_particles PRIVATE infobot_scenarios infobot_flags box2d::box2d)
infobot_link_registries(infobot_bench_particles)
set_target_properties(infobot_bench_particles PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The grids: no LibTorch, allocations counted like the particle bench.
add_executable(infobot_bench_grid grid_bench.cpp ${PROJECT_SOURCE_DIR}/tests/alloc_counter.cpp)
target_link_libraries(infobot_bench_grid PRIVATE infobot_scenarios infobot_flags)
infobot_link_registries(infobot_bench_grid)
set_target_properties(infobot_bench_grid PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Single-thread small sgemm on the dense layers' shapes: OpenBLAS (libblas.so.3, linked as
# agents/ links it), BLIS, libxsmm and Eigen. No LibTorch. libblas.so.3 must come before BLIS on the
# link line: both export cblas_sgemm and sgemm_, and the first library serves those names (the
# bench checks at run time that cblas_sgemm and bli_sgemm come from different libraries).
find_library(INFOBOT_BLIS NAMES blis)
find_path(INFOBOT_BLIS_INCLUDE blis.h)
find_library(INFOBOT_XSMM NAMES libxsmm.a xsmm)
find_path(INFOBOT_XSMM_INCLUDE libxsmm.h)
if(NOT INFOBOT_BLIS OR NOT INFOBOT_BLIS_INCLUDE OR NOT INFOBOT_XSMM OR NOT INFOBOT_XSMM_INCLUDE)
  message(FATAL_ERROR "infobot: BLIS or libxsmm not found; install the Debian packages 'libblis-dev' and "
                      "'libxsmm-dev' (scripts/setup installs everything missing)")
endif()
add_executable(infobot_bench_gemm gemm_bench.cpp)
target_include_directories(infobot_bench_gemm SYSTEM PRIVATE ${INFOBOT_BLIS_INCLUDE} ${INFOBOT_XSMM_INCLUDE})
target_link_libraries(infobot_bench_gemm PRIVATE infobot_flags Eigen3::Eigen ${INFOBOT_BLAS3} ${INFOBOT_BLIS}
                      ${INFOBOT_XSMM} ${CMAKE_DL_LIBS} pthread rt m)
set_target_properties(infobot_bench_gemm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
