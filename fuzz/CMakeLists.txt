# fuzz/: libFuzzer harnesses over the loaders (only with INFOBOT_FUZZ, which needs clang; scripts/fuzz
# configures build-fuzz/ and runs them). Our libraries are built with libFuzzer's coverage
# instrumentation and ASan + UBSan (cmake/InfobotTargets.cmake); each harness links -fsanitize=fuzzer.
function(infobot_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE INFOBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  infobot_link_registries(${name})
endfunction()

infobot_fuzzer(json_fuzz json_fuzz.cpp)
target_link_libraries(json_fuzz PRIVATE infobot_runner)

infobot_fuzzer(env_state_fuzz env_state_fuzz.cpp)
target_link_libraries(env_state_fuzz PRIVATE infobot_scenarios)

infobot_fuzzer(checkpoint_fuzz checkpoint_fuzz.cpp)
target_link_libraries(checkpoint_fuzz PRIVATE infobot_train)
infobot_link_trainers(checkpoint_fuzz)
