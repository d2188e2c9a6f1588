# cmake/InfobotTargets.cmake — the helpers every folder's CMakeLists uses.
#
#   infobot_flags               interface target: warnings (-Werror on our code only), the source
#                               root on the include path, the sanitizers when INFOBOT_SANITIZE is on
#   infobot_scenario_library()  declares an environment folder's library: its scenarios register
#                               from static initialisers, so every executable links it whole
#   infobot_link_scenarios(T)   links every scenario library into executable T, whole-archive
#   infobot_layering_check()    a CTest test that fails when a folder includes a higher layer

add_library(infobot_flags INTERFACE)
target_compile_options(infobot_flags INTERFACE -Wall -Wextra -Werror)
target_include_directories(infobot_flags INTERFACE ${PROJECT_SOURCE_DIR})
if(INFOBOT_SANITIZE)
  target_compile_options(infobot_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                 -fno-sanitize-recover=undefined)
  target_link_options(infobot_flags INTERFACE -fsanitize=address,undefined)
endif()

# An environment folder's library (particles/, gridworld/, control/, atari/ ...). Adding a folder
# is its own CMakeLists calling this; nothing above it is edited.
set_property(GLOBAL PROPERTY INFOBOT_SCENARIO_LIBS "")
function(infobot_scenario_library name)
  add_library(${name} STATIC ${ARGN})
  set_property(GLOBAL APPEND PROPERTY INFOBOT_SCENARIO_LIBS ${name})
endfunction()

# Whole-archive linking keeps the registration objects that nothing references by name. Call it
# after every environment folder has been added (the top-level CMakeLists adds them first).
function(infobot_link_scenarios target)
  get_property(libs GLOBAL PROPERTY INFOBOT_SCENARIO_LIBS)
  foreach(lib ${libs})
    target_link_libraries(${target} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,${lib}>")
  endforeach()
endfunction()
