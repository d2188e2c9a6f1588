// core/error.h — the typed errors of infobot.
//
// ConfigError is what a user can fix: a bad JSON file, an unknown key, a value out of range. Its
// message always starts with the JSON path (RFC 6901 pointer, "/scenario/params/num_agents") or
// the file name, then says what was expected and what was found, so the CLI can print it as one
// line and exit with status 2. Internal invariants use INFOBOT_CHECK, which is always on and
// prints its operands.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace infobot {

// An error in user input. `path` is a JSON pointer ("" for the document root) or a file name.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& path, const std::string& message);
  const std::string& path() const { return path_; }
  const std::string& detail() const { return detail_; }

 private:
  std::string path_;
  std::string detail_;
};

// A runtime fault that is not a config error (I/O failure, NaN in a loss, bad action).
class RuntimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `s` with newlines, tabs and other control characters written as \n, \t, \x01: a message
// built from user input stays one line (ConfigError's message is escaped this way).
std::string EscapeControl(const std::string& s);

// Levenshtein edit distance, for "did you mean" suggestions.
int EditDistance(const std::string& a, const std::string& b);

// The closest candidate to `word`, or "" when none is close enough to be a useful suggestion.
std::string ClosestMatch(const std::string& word, const std::vector<std::string>& candidates);

// "a", "b" or "c" — for messages listing allowed values.
std::string JoinQuoted(const std::vector<std::string>& items, const std::string& last_sep = " or ");

// Appends a key (escaped per RFC 6901) or an array index to a JSON pointer.
std::string JoinPath(const std::string& parent, const std::string& key);
std::string JoinPath(const std::string& parent, size_t index);

namespace detail {
[[noreturn]] void CheckFailed(const char* file, int line, const char* expr, const std::string& operands);
template <typename A, typename B>
std::string Operands(const A& a, const B& b) {
  std::ostringstream s;
  s << " (" << a << " vs " << b << ")";
  return s.str();
}
}  // namespace detail

}  // namespace infobot

// Always-on invariant checks (not for user errors: those throw ConfigError).
#define INFOBOT_CHECK(cond)                                                         \
  do {                                                                              \
    if (!(cond)) ::infobot::detail::CheckFailed(__FILE__, __LINE__, #cond, "");     \
  } while (0)
#define INFOBOT_CHECK_OP(a, op, b)                                                  \
  do {                                                                              \
    if (!((a)op(b)))                                                                \
      ::infobot::detail::CheckFailed(__FILE__, __LINE__, #a " " #op " " #b,         \
                                     ::infobot::detail::Operands((a), (b)));        \
  } while (0)
#define INFOBOT_CHECK_EQ(a, b) INFOBOT_CHECK_OP(a, ==, b)
#define INFOBOT_CHECK_LT(a, b) INFOBOT_CHECK_OP(a, <, b)
#define INFOBOT_CHECK_LE(a, b) INFOBOT_CHECK_OP(a, <=, b)
#define INFOBOT_CHECK_GE(a, b) INFOBOT_CHECK_OP(a, >=, b)
