# cmake/InfobotTargets.cmake — the helpers every folder's CMakeLists uses.
#
#   infobot_flags               interface target: warnings (-Werror on our code only), the source
#                               root on the include path, the sanitizers when INFOBOT_SANITIZE is on,
#                               and libFuzzer's coverage instrumentation with them when INFOBOT_FUZZ is
#   infobot_registry_library()  a torch-free library whose objects register something from static
#                               initialisers (scenarios, algorithm parameter tables): executables
#                               link it whole, and nothing links it otherwise
#   infobot_scenario_library()  an environment folder's library (a registry library)
#   infobot_trainer_library()   the same for libraries that register trainers (LibTorch)
#   infobot_link_registries(T)  links every registry library into executable T, whole-archive
#   infobot_link_trainers(T)    links every trainer library into executable T, whole-archive

add_library(infobot_flags INTERFACE)
target_compile_options(infobot_flags INTERFACE -Wall -Wextra -Werror)
target_include_directories(infobot_flags INTERFACE ${PROJECT_SOURCE_DIR})
if(INFOBOT_SANITIZE OR INFOBOT_FUZZ)
  target_compile_options(infobot_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                 -fno-sanitize-recover=undefined)
  target_link_options(infobot_flags INTERFACE -fsanitize=address,undefined)
endif()
if(INFOBOT_FUZZ)
  # Coverage feedback in every library of ours; the harnesses themselves link -fsanitize=fuzzer
  # (fuzz/CMakeLists.txt). Warnings stay on but are not errors: gcc's set is the contract.
  target_compile_options(infobot_flags INTERFACE -fsanitize=fuzzer-no-link -Wno-error)
endif()

# Libraries with static registrations. Adding an environment folder (particles/, gridworld/,
# control/, atari/ ...) is its own CMakeLists calling infobot_scenario_library; nothing above it is
# edited. Whole-archive linking keeps the registration objects that nothing references by name; a
# library linked whole must not also be linked plainly (CMake refuses the mix), so these libraries
# are only ever linked through the two functions below. Call those after every folder has been
# added (the top-level CMakeLists adds the folders first).
set_property(GLOBAL PROPERTY INFOBOT_REGISTRY_LIBS "")
set_property(GLOBAL PROPERTY INFOBOT_TRAINER_LIBS "")
function(infobot_registry_library name)
  add_library(${name} STATIC ${ARGN})
  set_property(GLOBAL APPEND PROPERTY INFOBOT_REGISTRY_LIBS ${name})
endfunction()
function(infobot_scenario_library name)
  infobot_registry_library(${name} ${ARGN})
endfunction()
function(infobot_trainer_library name)
  add_library(${name} STATIC ${ARGN})
  set_property(GLOBAL APPEND PROPERTY INFOBOT_TRAINER_LIBS ${name})
endfunction()

# Links every library listed in the global property `list` into `target`, whole-archive.
function(_infobot_link_whole target list)
  get_property(libs GLOBAL PROPERTY ${list})
  foreach(lib ${libs})
    target_link_libraries(${target} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,${lib}>")
  endforeach()
endfunction()
function(infobot_link_registries target)
  _infobot_link_whole(${target} INFOBOT_REGISTRY_LIBS)
endfunction()
function(infobot_link_trainers target)
  _infobot_link_whole(${target} INFOBOT_TRAINER_LIBS)
endfunction()
