// tests/core/json_reader_test.cpp — what the strict JSON reader refuses beyond syntax, each with
// the file and its line and column: nesting past the depth limit (objects and arrays), a repeated
// key, a number beyond double's range; a UTF-8 byte order mark is accepted; LoadJsonFile takes
// regular files only, up to the size limit; messages stay on one line.
#include "core/json_reader.h"

#include <catch2/catch.hpp>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

using namespace infobot;
namespace fs = std::filesystem;

namespace {
std::string ParseError(const std::string& text) {
  try {
    ParseJson(text, "f.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}
std::string LoadError(const std::string& path) {
  try {
    LoadJsonFile(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST_CASE("json: deep nesting, repeated keys and huge numbers are refused with their position", "[json]") {
  const std::string arrays(200000, '['), objects = [] {
    std::string s;
    for (int i = 0; i < 80000; ++i) s += "{\"a\":";
    return s;
  }();
  CHECK_THAT(ParseError(arrays), Catch::StartsWith("f.json: at line 1, column 65: nested deeper than 64"));
  CHECK_THAT(ParseError(objects), Catch::Contains("nested deeper than 64 objects and arrays"));
  std::string ok;  // exactly the limit parses
  for (size_t i = 0; i < kMaxJsonDepth; ++i) ok += "[";
  for (size_t i = 0; i < kMaxJsonDepth; ++i) ok += "]";
  CHECK(ParseJson(ok, "f.json").is_array());

  CHECK(ParseError("{\"a\": 1,\n \"b\": {\"a\": 2},\n \"a\": 3}") ==
        "f.json: at line 3, column 2: duplicate key \"a\" (first at line 1, column 2); each key may appear once");
  CHECK(ParseJson("{\"a\": {\"a\": 1}, \"b\": [{\"a\": 1}, {\"a\": 2}]}", "f.json").is_object());  // other objects

  CHECK(ParseError("{\"x\":\n  1e400}") == "f.json: at line 2, column 3: the number 1e400 is beyond double's range");
  CHECK(ParseError("[-1e999]") == "f.json: at line 1, column 2: the number -1e999 is beyond double's range");
  CHECK(ParseJson("[1e300, -2.5e-320]", "f.json").size() == 2);

  CHECK(ParseJson("\xEF\xBB\xBF{\"a\": 1}", "f.json")["a"] == 1);  // a UTF-8 BOM: accepted
  CHECK_THAT(ParseError("{\"a\" 1}"), Catch::StartsWith("f.json: invalid JSON at line 1, column 6"));
}

TEST_CASE("json: LoadJsonFile reads regular files only, up to the size limit", "[json]") {
  const fs::path dir = fs::temp_directory_path() / ("infobot_json_" + std::to_string(getpid()));
  fs::create_directories(dir);
  CHECK(LoadError(dir.string()) == dir.string() + ": is a folder; expected a JSON file");
  const std::string fifo = (dir / "fifo").string();
  REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_THAT(LoadError(fifo), Catch::Contains("is not a regular file"));  // and does not hang
  CHECK_THAT(LoadError("/dev/zero"), Catch::Contains("is not a regular file"));
  const fs::path big = dir / "big.json";
  { std::ofstream(big) << "[]"; }
  fs::resize_file(big, static_cast<uintmax_t>(kMaxJsonBytes) + 1);  // sparse
  CHECK_THAT(LoadError(big.string()), Catch::Contains("over the 16 MiB limit"));
  CHECK_THAT(LoadError((dir / "none.json").string()), Catch::Contains("cannot open the file"));
  fs::remove_all(dir);
}

TEST_CASE("errors: control characters from the input are escaped, the message stays one line", "[json]") {
  const ConfigError e("/scenario/params/a\nb", "unknown key \"x\ty\x01\"");
  const std::string what = e.what();
  CHECK(what.find('\n') == std::string::npos);
  CHECK(what == "/scenario/params/a\\nb: unknown key \"x\\ty\\x01\"");
}
