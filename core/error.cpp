// core/error.cpp — ConfigError formatting and the suggestion helpers.
#include "core/error.h"

#include <algorithm>
#include <cstdio>

namespace infobot {

namespace {
std::string Format(const std::string& path, const std::string& message) {
  return EscapeControl((path.empty() ? std::string("(document root)") : path) + ": " + message);
}
}  // namespace

std::string EscapeControl(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

ConfigError::ConfigError(const std::string& path, const std::string& message)
    : std::runtime_error(Format(path, message)), path_(path), detail_(message) {}

int EditDistance(const std::string& a, const std::string& b) {
  // Optimal string alignment distance: insertions, deletions, substitutions and adjacent
  // transpositions ("sotf" -> "soft") each cost one.
  const size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (size_t i = 1; i <= n; ++i) {
    for (size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

std::string ClosestMatch(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  int best_d = 1 << 30;
  for (const auto& c : candidates) {
    const int d = EditDistance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  // Accept a suggestion when at most about a third of the letters differ (and always for one edit).
  const int limit = std::max<int>(1, static_cast<int>(std::max(word.size(), best.size())) / 3);
  return best_d <= limit ? best : std::string();
}

std::string JoinQuoted(const std::vector<std::string>& items, const std::string& last_sep) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += (i + 1 == items.size()) ? last_sep : std::string(", ");
    out += "\"" + items[i] + "\"";
  }
  return out;
}

std::string JoinPath(const std::string& parent, const std::string& key) {
  std::string escaped;
  for (char c : key) {
    if (c == '~')
      escaped += "~0";
    else if (c == '/')
      escaped += "~1";
    else
      escaped += c;
  }
  return parent + "/" + escaped;
}

std::string JoinPath(const std::string& parent, size_t index) {
  return parent + "/" + std::to_string(index);
}

namespace detail {
void CheckFailed(const char* file, int line, const char* expr, const std::string& operands) {
  std::ostringstream s;
  s << "internal check failed at " << file << ":" << line << ": " << expr << operands;
  throw std::logic_error(s.str());
}
}  // namespace detail

}  // namespace infobot
