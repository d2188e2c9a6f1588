// tests/runner/temp_dir.h — a fresh, empty folder under the system's temporary directory for the
// runner tests that write run files (report, TensorBoard events).
#pragma once

#include <filesystem>
#include <string>

namespace infobot::testing {

// <tmp>/infobot_<name>, emptied and created.
inline std::filesystem::path TempDir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / ("infobot_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace infobot::testing
