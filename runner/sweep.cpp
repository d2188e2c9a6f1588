// runner/sweep.cpp — see sweep.h.
#include "runner/sweep.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "runner/experiment.h"

namespace infobot::runner {

namespace {

// One key of a sweep: where it was written, the keys of its path, and its values with their names.
struct SweepKey {
  std::string key, where;         // as written; its path in the file
  std::vector<std::string> keys;  // SplitSetPath(key)
  std::vector<Json> values;
  std::vector<std::string> parts;  // "<last key>-<value>" per value
};

// The shortest %g form that reads back as `x`, its exponent without '+' and leading zeros; a
// whole number below 1e6 in plain digits (10, not 1e1).
std::string ShortestNumber(double x) {
  char b[40];
  if (x == std::floor(x) && std::fabs(x) < 1e6) {
    std::snprintf(b, sizeof(b), "%.0f", x);
    return b;
  }
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(b, sizeof(b), "%.*g", prec, x);
    if (std::strtod(b, nullptr) == x) break;
  }
  std::string s = b;
  const size_t e = s.find('e');
  if (e == std::string::npos) return s;
  size_t d = e + 1;
  const bool negative = s[d] == '-';
  if (s[d] == '-' || s[d] == '+') ++d;
  while (d + 1 < s.size() && s[d] == '0') ++d;
  return s.substr(0, e) + "e" + (negative ? "-" : "") + s.substr(d);
}

bool NameChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
}

// Reads one key of the sweep: its path, its list, and the name part of each value.
SweepKey ReadKey(const std::string& key, const Json& list, const std::string& where) {
  SweepKey k{key, where, SplitSetPath(key, where), {}, {}};
  static const char* kReserved[] = {"sweep", "variants", "variant", "sweep_point"};
  for (const char* r : kReserved)
    if (k.keys[0] == r)
      throw ConfigError(where, "\"" + k.keys[0] +
                                   "\" cannot be swept: the sweep makes the variants, their names and "
                                   "their sweep_point itself");
  const std::string& last = k.keys.back();
  for (char c : last)
    if (!NameChar(c))
      throw ConfigError(where, "the last key \"" + last + "\" names the points (<variant>." + last +
                                   "-<value>) and a variant name may hold only letters, digits, '_', '-' and '.'");
  if (!list.is_array() || list.empty())
    throw ConfigError(where, "expected a non-empty list of values to sweep ([0.001, 0.0003]), got " +
                                 (list.is_array() ? std::string("an empty array") : DescribeValue(list)));
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string value = SweepValueName(list[i]);
    if (value.empty())
      throw ConfigError(JoinPath(where, i),
                        "a swept value names its point, so it must be a number, a boolean or a "
                        "string of letters, digits, '_', '-' and '.'; got " +
                            DescribeValue(list[i]));
    const std::string part = last + "-" + value;
    for (size_t j = 0; j < k.parts.size(); ++j)
      if (k.parts[j] == part)
        throw ConfigError(JoinPath(where, i), DescribeValue(list[i]) + " gives the same point name (\"" + part +
                                                  "\") as " + DescribeValue(list[j]) + " at " + JoinPath(where, j));
    k.values.push_back(list[i]);
    k.parts.push_back(part);
  }
  return k;
}

// The sweep's keys in the order of their paths, each with where it was written; two keys naming
// one value and more than kMaxSweepPoints combinations are refused.
std::vector<SweepKey> ReadKeys(const Json& sweep, const Json& patch, const std::string& vpath) {
  const Json* own =
      patch.is_object() && patch.contains("sweep") && patch["sweep"].is_object() ? &patch["sweep"] : nullptr;
  std::vector<SweepKey> keys;
  for (auto it = sweep.begin(); it != sweep.end(); ++it) {
    const std::string where =
        JoinPath(own && own->contains(it.key()) ? vpath + "/sweep" : std::string("/sweep"), it.key());
    keys.push_back(ReadKey(it.key(), it.value(), where));
    for (size_t j = 0; j + 1 < keys.size(); ++j)
      if (keys[j].keys == keys.back().keys)
        throw ConfigError(where, "names the same value as " + keys[j].where + "; sweep it once");
  }
  // "agent.bonus.beta" before "/agent/options/lr": by the keys, whichever syntax wrote them.
  std::stable_sort(keys.begin(), keys.end(), [](const SweepKey& a, const SweepKey& b) { return a.keys < b.keys; });
  size_t points = 1;
  for (const SweepKey& k : keys) {
    points *= k.values.size();
    if (points > kMaxSweepPoints)
      throw ConfigError(k.where, "the sweep makes more than " + std::to_string(kMaxSweepPoints) +
                                     " points for one variant; sweep fewer values or split the experiment");
  }
  return keys;
}

// The point of `keys` at `index` (one value index per key).
SweepPoint MakePoint(const Json& doc, const std::string& variant, const std::vector<SweepKey>& keys,
                     const std::vector<size_t>& index) {
  SweepPoint p{variant, variant, doc, keys[0].where, {}};
  Json values = Json::object();
  for (size_t k = 0; k < keys.size(); ++k) {
    const Json& v = keys[k].values[index[k]];
    SetAtKeys(p.doc, keys[k].keys, v, keys[k].where);
    p.name += "." + keys[k].parts[index[k]];
    values[keys[k].key] = v;
    std::string pointer;
    for (const std::string& key : keys[k].keys) pointer = JoinPath(pointer, key);
    p.swept.emplace_back(pointer, keys[k].where);
  }
  CheckName(p.name, keys[0].where);
  p.doc["variant"] = p.name;
  p.doc["sweep_point"] = {{"base", variant}, {"values", values}};
  return p;
}

}  // namespace

std::string SweepValueName(const Json& v) {
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return v.dump();
  if (v.is_number_float()) return ShortestNumber(v.get<double>());
  if (!v.is_string()) return "";
  const std::string s = v.get<std::string>();
  for (char c : s)
    if (!NameChar(c)) return "";
  return s;
}

std::vector<SweepPoint> ExpandSweep(const Json& merged, const std::string& variant, const Json& patch,
                                    const std::string& vpath) {
  const bool own = patch.is_object() && patch.contains("sweep");
  const std::string where = own ? vpath + "/sweep" : std::string("/sweep");
  Json doc = merged;
  const Json sweep = doc.contains("sweep") ? doc["sweep"] : Json::object();
  doc.erase("sweep");
  if (!sweep.is_object())
    throw ConfigError(
        where, "expected an object of paths and value lists ({\"agent.options.lr\": [0.001, 0.0003]}), got " +
                   DescribeValue(sweep) + (sweep.is_null() ? " (null drops a sweep only in a variant's patch)" : ""));
  if (sweep.empty()) {
    const Json* point = doc.contains("sweep_point") ? &doc["sweep_point"] : nullptr;
    const bool written = point && point->is_object() && point->contains("base") && (*point)["base"].is_string();
    return {SweepPoint{variant, written ? (*point)["base"].get<std::string>() : variant, doc, vpath, {}}};
  }
  if (doc.contains("sweep_point"))
    throw ConfigError(
        patch.is_object() && patch.contains("sweep_point") ? vpath + "/sweep_point" : std::string("/sweep_point"),
        "sweep_point is written by the sweep into each of its points; remove it (or the sweep)");
  const std::vector<SweepKey> keys = ReadKeys(sweep, patch, vpath);
  std::vector<SweepPoint> points;
  std::vector<size_t> index(keys.size(), 0);
  while (true) {
    points.push_back(MakePoint(doc, variant, keys, index));
    size_t k = keys.size();  // the next combination: the last key varies fastest
    while (k > 0 && ++index[k - 1] == keys[k - 1].values.size()) index[--k] = 0;
    if (k == 0) break;
  }
  return points;
}

const std::string* SweptKeyAt(const SweepPoint& p, const std::string& error_path) {
  for (const auto& [pointer, key] : p.swept)
    if (error_path == pointer || error_path.rfind(pointer + "/", 0) == 0) return &key;
  return nullptr;
}

}  // namespace infobot::runner
