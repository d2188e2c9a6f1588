// tests/core/files_test.cpp — WriteFileAtomic: the new content replaces the old at once; a write
// that fails (here a file size limit, as a full disk fails) keeps the old file, removes the
// temporary, and names the file and the reason.
#include "core/files.h"

#include <catch2/catch.hpp>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"

using namespace infobot;
namespace fs = std::filesystem;

namespace {
std::string Read(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("WriteFileAtomic replaces a file, and a failed write keeps the old one", "[files]") {
  const fs::path dir = fs::temp_directory_path() / ("infobot_files_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "latest.pt").string();
  WriteFileAtomic(path, "old");
  WriteFileAtomic(path, "new content");
  CHECK(Read(path) == "new content");

  // A 4 KiB limit on file sizes, with SIGXFSZ ignored (as `infobot train` does): the write of
  // 64 KiB fails with EFBIG.
  rlimit old_limit{};
  getrlimit(RLIMIT_FSIZE, &old_limit);
  auto* old_handler = signal(SIGXFSZ, SIG_IGN);
  rlimit small = old_limit;
  small.rlim_cur = 4096;
  REQUIRE(setrlimit(RLIMIT_FSIZE, &small) == 0);
  std::string error;
  try {
    WriteFileAtomic(path, std::string(65536, 'x'));
  } catch (const RuntimeError& e) {
    error = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old_limit);
  signal(SIGXFSZ, old_handler);
  CHECK(error.find("cannot write " + path) != std::string::npos);
  CHECK(error.find("File too large") != std::string::npos);
  CHECK(Read(path) == "new content");  // the previous file is intact
  CHECK_FALSE(fs::exists(path + ".tmp"));

  // An unwritable folder names the file too.
  CHECK_THROWS_WITH(WriteFileAtomic("/proc/infobot/x.json", "{}"), Catch::Contains("cannot write /proc/infobot/x.json"));
  fs::remove_all(dir);
}
