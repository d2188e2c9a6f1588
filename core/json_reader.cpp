// core/json_reader.cpp — see json_reader.h.
#include "core/json_reader.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <unordered_map>

namespace infobot {

namespace {

// nlohmann reports a byte offset; users want a line and a column.
void LineColumn(const std::string& text, size_t byte, size_t* line, size_t* column) {
  *line = 1;
  *column = 1;
  const size_t end = std::min(byte, text.size());
  for (size_t i = 0; i + 1 < end; ++i) {
    if (text[i] == '\n') {
      ++*line;
      *column = 1;
    } else {
      ++*column;
    }
  }
}

std::string FormatNumber(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

std::string RangeText(int64_t min, int64_t max) {
  if (min == std::numeric_limits<int64_t>::min() && max == std::numeric_limits<int64_t>::max())
    return "an integer";
  if (max == std::numeric_limits<int64_t>::max()) return "an integer >= " + std::to_string(min);
  return "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
}

std::string RangeText(double min, double max) {
  const bool lo = std::isfinite(min), hi = std::isfinite(max);
  if (!lo && !hi) return "a number";
  if (!hi) return "a number >= " + FormatNumber(min);
  if (!lo) return "a number <= " + FormatNumber(max);
  return "a number in [" + FormatNumber(min) + ", " + FormatNumber(max) + "]";
}

// What nlohmann accepts but we refuse, found in one pass over the text before it parses: nesting
// deeper than kMaxJsonDepth (a deep document overflows the stack of the recursive copies that
// follow), a key repeated in one object (nlohmann keeps the last silently), and a number beyond
// double's range (nlohmann's error has no position). Strings are skipped with their escapes; a
// syntax error is left to nlohmann, which reports its own position.
class PreScan {
 public:
  PreScan(const std::string& text, const std::string& source) : t_(text), source_(source) {}

  void Run() {
    struct Scope {
      bool object;
      std::unordered_map<std::string, size_t> keys;  // raw key text -> byte offset
      bool expect_key;
    };
    std::vector<Scope> stack;
    size_t i = 0;
    while (i < t_.size()) {
      const char c = t_[i];
      if (c == '"') {
        const size_t start = i;
        const std::string s = SkipString(&i);
        if (!stack.empty() && stack.back().object && stack.back().expect_key) {
          const auto [it, fresh] = stack.back().keys.emplace(s, start);
          if (!fresh)
            Fail(start, "duplicate key \"" + s + "\" (first at " + Where(it->second) + "); each key may appear once");
          stack.back().expect_key = false;
        }
        continue;
      }
      if (c == '{' || c == '[') {
        if (stack.size() >= kMaxJsonDepth)
          Fail(i, "nested deeper than " + std::to_string(kMaxJsonDepth) + " objects and arrays (the limit)");
        stack.push_back({c == '{', {}, c == '{'});
      } else if (c == '}' || c == ']') {
        if (!stack.empty()) stack.pop_back();
      } else if (c == ',') {
        if (!stack.empty() && stack.back().object) stack.back().expect_key = true;
      } else if (c == '-' || (c >= '0' && c <= '9')) {
        const size_t start = i;
        while (i < t_.size() && std::strchr("+-0123456789.eE", t_[i]) != nullptr) ++i;
        const double v = std::strtod(t_.substr(start, i - start).c_str(), nullptr);
        if (!std::isfinite(v))
          Fail(start, "the number " + t_.substr(start, std::min<size_t>(i - start, 40)) + " is beyond double's range");
        continue;
      }
      ++i;
    }
  }

 private:
  // Skips the string starting at t_[*i] (a quote); returns its raw content.
  std::string SkipString(size_t* i) {
    const size_t start = ++*i;
    while (*i < t_.size() && t_[*i] != '"') *i += t_[*i] == '\\' ? 2 : 1;
    const size_t end = std::min(*i, t_.size());
    ++*i;
    return t_.substr(start, end - start);
  }
  std::string Where(size_t byte) const {
    size_t line = 0, column = 0;
    LineColumn(t_, byte + 1, &line, &column);
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
  }
  [[noreturn]] void Fail(size_t byte, const std::string& what) const {
    throw ConfigError(source_, "at " + Where(byte) + ": " + what);
  }
  const std::string& t_;
  const std::string& source_;
};

}  // namespace

Json ParseJson(const std::string& text, const std::string& source) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw ConfigError(source, "the file is empty; expected a JSON object");
  PreScan(text, source).Run();
  try {
    return Json::parse(text);  // a UTF-8 byte order mark at the start is accepted (skipped)
  } catch (const Json::out_of_range& e) {
    throw ConfigError(source, std::string("invalid JSON: ") + e.what());
  } catch (const Json::parse_error& e) {
    size_t line = 0, column = 0;
    LineColumn(text, e.byte, &line, &column);
    std::string what = e.what();
    // Keep nlohmann's explanation ("syntax error while parsing object - ...") but drop its prefix.
    const auto pos = what.find("syntax error");
    if (pos != std::string::npos) what = what.substr(pos);
    throw ConfigError(source, "invalid JSON at line " + std::to_string(line) + ", column " +
                                  std::to_string(column) + ": " + what);
  }
}

Json LoadJsonFile(const std::string& file) {
  struct stat st {};
  if (stat(file.c_str(), &st) != 0)
    throw ConfigError(file, "cannot open the file (does it exist and is it readable?)");
  if (S_ISDIR(st.st_mode)) throw ConfigError(file, "is a folder; expected a JSON file");
  if (!S_ISREG(st.st_mode))
    throw ConfigError(file, "is not a regular file (a pipe, socket or device); expected a JSON file");
  if (st.st_size > kMaxJsonBytes)
    throw ConfigError(file, "is " + std::to_string(st.st_size) + " bytes, over the " +
                                std::to_string(kMaxJsonBytes >> 20) + " MiB limit for JSON input files");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file, "cannot open the file (does it exist and is it readable?)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return ParseJson(buffer.str(), file);
}

std::string DescribeValue(const Json& v) {
  if (v.is_object()) return "an object";
  if (v.is_array()) return "an array";
  if (v.is_null()) return "null";
  std::string s = v.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

int64_t ReadInt(const Json& v, const std::string& path, int64_t min, int64_t max) {
  const std::string expected = "expected " + RangeText(min, max) + ", got ";
  int64_t x = 0;
  if (v.is_number_integer()) {
    if (v.is_number_unsigned() && v.get<uint64_t>() > static_cast<uint64_t>(max))
      throw ConfigError(path, expected + DescribeValue(v));
    x = v.get<int64_t>();
  } else if (v.is_number_float()) {
    const double d = v.get<double>();
    // 3.0 is accepted as 3; 2.5 is not an integer.
    if (!(std::floor(d) == d) || std::fabs(d) > 9e15) throw ConfigError(path, expected + DescribeValue(v));
    x = static_cast<int64_t>(d);
  } else {
    throw ConfigError(path, expected + DescribeValue(v));
  }
  if (x < min || x > max) throw ConfigError(path, expected + DescribeValue(v));
  return x;
}

double ReadFloat(const Json& v, const std::string& path, double min, double max) {
  if (!v.is_number()) throw ConfigError(path, "expected " + RangeText(min, max) + ", got " + DescribeValue(v));
  const double x = v.get<double>();
  if (!std::isfinite(x) || x < min || x > max)
    throw ConfigError(path, "expected " + RangeText(min, max) + ", got " + DescribeValue(v));
  return x;
}

bool ReadBool(const Json& v, const std::string& path) {
  if (!v.is_boolean()) throw ConfigError(path, "expected true or false, got " + DescribeValue(v));
  return v.get<bool>();
}

std::string ReadString(const Json& v, const std::string& path) {
  if (!v.is_string()) throw ConfigError(path, "expected a string, got " + DescribeValue(v));
  return v.get<std::string>();
}

std::string ReadChoice(const Json& v, const std::string& path, const std::vector<std::string>& choices) {
  if (!v.is_string()) throw ConfigError(path, "expected one of " + JoinQuoted(choices) + ", got " + DescribeValue(v));
  const std::string s = v.get<std::string>();
  if (std::find(choices.begin(), choices.end(), s) != choices.end()) return s;
  std::string msg = "expected one of " + JoinQuoted(choices) + ", got " + DescribeValue(v);
  const std::string near = ClosestMatch(s, choices);
  if (!near.empty()) msg += "; did you mean \"" + near + "\"?";
  throw ConfigError(path, msg);
}

ObjectReader::ObjectReader(const Json& object, std::string path) : object_(object), path_(std::move(path)) {
  if (!object_.is_object()) throw ConfigError(path_, "expected a JSON object, got " + DescribeValue(object_));
}

void ObjectReader::Declare(const std::string& key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.push_back(key);
}

bool ObjectReader::Has(const std::string& key) {
  Declare(key);
  return object_.contains(key);
}

const Json& ObjectReader::Required(const std::string& key) {
  Declare(key);
  auto it = object_.find(key);
  if (it == object_.end()) throw ConfigError(PathOf(key), "missing required key \"" + key + "\"");
  return *it;
}

const Json* ObjectReader::Optional(const std::string& key) {
  Declare(key);
  auto it = object_.find(key);
  return it == object_.end() ? nullptr : &*it;
}

std::string ObjectReader::String(const std::string& key, const std::string& fallback) {
  const Json* v = Optional(key);
  return v ? ReadString(*v, PathOf(key)) : fallback;
}

std::string ObjectReader::RequiredString(const std::string& key) { return ReadString(Required(key), PathOf(key)); }

std::string ObjectReader::Choice(const std::string& key, const std::string& fallback,
                                 const std::vector<std::string>& choices) {
  const Json* v = Optional(key);
  return v ? ReadChoice(*v, PathOf(key), choices) : fallback;
}

int64_t ObjectReader::Int(const std::string& key, int64_t fallback, int64_t min, int64_t max) {
  const Json* v = Optional(key);
  return v ? ReadInt(*v, PathOf(key), min, max) : fallback;
}

double ObjectReader::Float(const std::string& key, double fallback, double min, double max) {
  const Json* v = Optional(key);
  return v ? ReadFloat(*v, PathOf(key), min, max) : fallback;
}

bool ObjectReader::Bool(const std::string& key, bool fallback) {
  const Json* v = Optional(key);
  return v ? ReadBool(*v, PathOf(key)) : fallback;
}

void ObjectReader::Finish() const {
  for (auto it = object_.begin(); it != object_.end(); ++it) {
    if (std::find(known_.begin(), known_.end(), it.key()) != known_.end()) continue;
    std::string msg = "unknown key";
    const std::string near = ClosestMatch(it.key(), known_);
    if (!near.empty()) msg += "; did you mean \"" + near + "\"?";
    msg += " (allowed: " + JoinQuoted(known_, ", ") + ")";
    throw ConfigError(PathOf(it.key()), msg);
  }
}

}  // namespace infobot
