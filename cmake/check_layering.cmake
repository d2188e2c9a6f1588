# cmake/check_layering.cmake — fails when a folder includes a folder above it, or when code below
# agents/ includes LibTorch. Run by CTest (test `layering`) as
#   cmake -DSOURCE_DIR=<root> -P cmake/check_layering.cmake
#
# The layers, lowest first (DESIGN.md): core <- scenarios <- render <- the environment folders
# (no LibTorch; none includes another) <- agents <- comm <- runner. bench/ and tests/ sit above
# everything and are not checked.
set(layers core scenarios render ENV agents comm runner)
set(env_folders particles gridworld control atari)

function(layer_of folder out)
  list(FIND env_folders ${folder} e)
  if(e GREATER -1)
    set(folder ENV)
  endif()
  list(FIND layers ${folder} i)
  set(${out} ${i} PARENT_SCOPE)
endfunction()

set(violations "")
foreach(folder core scenarios render ${env_folders} agents comm runner)
  if(NOT IS_DIRECTORY ${SOURCE_DIR}/${folder})
    continue()
  endif()
  layer_of(${folder} own)
  file(GLOB_RECURSE sources RELATIVE ${SOURCE_DIR} ${SOURCE_DIR}/${folder}/*.h ${SOURCE_DIR}/${folder}/*.cpp)
  foreach(src ${sources})
    file(STRINGS ${SOURCE_DIR}/${src} includes REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<]")
    foreach(line ${includes})
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[\"<]([^\">]*)[\">].*$" "\\1" target "${line}")
      string(REGEX MATCH "^[^/]+" top "${target}")
      if(own LESS 4 AND top MATCHES "^(torch|ATen|c10)$")
        list(APPEND violations "${src}: includes LibTorch (<${target}>), LibTorch stays in agents/ and above")
        continue()
      endif()
      if(NOT target MATCHES "/")
        continue()
      endif()
      layer_of(${top} theirs)
      if(theirs EQUAL -1)
        continue()  # a system or third-party header
      endif()
      if(theirs GREATER own)
        list(APPEND violations "${src}: includes ${target}, a higher layer than ${folder}/")
      elseif(theirs EQUAL own AND NOT top STREQUAL folder)
        list(APPEND violations "${src}: includes ${target}; environment folders do not include each other")
      endif()
    endforeach()
  endforeach()
endforeach()

if(violations)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "layering: lower layers include higher ones (core <- scenarios <- render <- "
                      "environments <- agents <- comm <- runner):\n  ${text}")
endif()
message(STATUS "layering: ok")
