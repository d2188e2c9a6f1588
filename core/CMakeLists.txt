# The lowest layer: typed errors, the strict JSON reader, the random generator. Depends on nothing
# of ours.
add_library(infobot_core STATIC
  error.cpp
  files.cpp
  json_reader.cpp
  zip_check.cpp
)
target_link_libraries(infobot_core PUBLIC infobot_flags nlohmann_json::nlohmann_json ZLIB::ZLIB)
