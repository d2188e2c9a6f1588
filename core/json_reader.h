// core/json_reader.h — strict JSON input: parsing with line/column errors, and ObjectReader,
// which reads one JSON object key by key and rejects whatever it was not asked for.
//
// Every value read through these helpers is checked for type and range, and every failure is a
// ConfigError naming the JSON pointer of the offending value:
//   /budget/num_envs: expected an integer in [1, 4096], got 0
//   /scenario/paramz: unknown key; did you mean "params"? (allowed: "name", "params")
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/error.h"

namespace infobot {

using Json = nlohmann::json;

// Limits on JSON input (experiment files, run files): nesting depth, and a file's size.
inline constexpr size_t kMaxJsonDepth = 64;
inline constexpr long long kMaxJsonBytes = 16ll << 20;  // 16 MiB

// Parses `text`; a syntax error becomes ConfigError("<source>", "invalid JSON at line L, column C: ...").
// Refused with their line and column too: nesting deeper than kMaxJsonDepth, a key repeated
// within one object, a number beyond double's range. A UTF-8 byte order mark is accepted.
Json ParseJson(const std::string& text, const std::string& source);
// Reads and parses a file; a missing or unreadable file, a folder, a pipe or device, or a file over
// kMaxJsonBytes is a ConfigError naming it.
Json LoadJsonFile(const std::string& file);

// A short rendering of a JSON value for messages ("three" in quotes, 2.5, an object as {...}).
std::string DescribeValue(const Json& v);

// Typed, range-checked reads of a single value at `path`.
int64_t ReadInt(const Json& v, const std::string& path, int64_t min, int64_t max);
double ReadFloat(const Json& v, const std::string& path, double min, double max);
bool ReadBool(const Json& v, const std::string& path);
std::string ReadString(const Json& v, const std::string& path);
// A string that must be one of `choices`.
std::string ReadChoice(const Json& v, const std::string& path, const std::vector<std::string>& choices);

// Reads a JSON object strictly. Each accessor declares a key as known (whether or not it is
// present); Finish() then rejects any key that no accessor declared, suggesting the closest one.
class ObjectReader {
 public:
  ObjectReader(const Json& object, std::string path);

  bool Has(const std::string& key);
  const Json& Required(const std::string& key);  // present, any type
  const Json* Optional(const std::string& key);  // nullptr when absent

  std::string String(const std::string& key, const std::string& fallback);
  std::string RequiredString(const std::string& key);
  std::string Choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& choices);
  int64_t Int(const std::string& key, int64_t fallback, int64_t min, int64_t max);
  double Float(const std::string& key, double fallback, double min, double max);
  bool Bool(const std::string& key, bool fallback);

  // The pointer of a key of this object.
  std::string PathOf(const std::string& key) const { return JoinPath(path_, key); }
  const std::string& path() const { return path_; }
  // Throws on the first key no accessor declared.
  void Finish() const;

 private:
  void Declare(const std::string& key);
  const Json& object_;
  std::string path_;
  std::vector<std::string> known_;
};

}  // namespace infobot
