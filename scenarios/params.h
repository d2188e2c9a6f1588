// scenarios/params.h — parameter tables (OpenSpiel's habit): every scenario declares its
// parameters once, with type, default, allowed range or values and a one-line doc. The table
// validates a JSON object of overrides (unknown names are errors, with the closest name
// suggested), fills in defaults, and yields an immutable Params. `infobot list` prints the tables.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "core/json_reader.h"

namespace infobot::scenarios {

enum class ParamType { kInt, kFloat, kBool, kChoice, kString };

struct ParamDef {
  std::string name;
  ParamType type = ParamType::kInt;
  Json default_value;
  double min = -std::numeric_limits<double>::infinity();  // kInt / kFloat
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices;  // kChoice
  std::string doc;

  std::string TypeName() const;   // "int", "float", "bool", "choice", "string"
  std::string RangeText() const;  // "[1, 16]", "\"a\" | \"b\"", ""
};

// The validated, fully resolved parameters of one scenario instance (every declared name present).
class Params {
 public:
  Params() = default;
  explicit Params(Json values) : values_(std::move(values)) {}
  int64_t Int(const std::string& name) const;
  double Float(const std::string& name) const;
  bool Bool(const std::string& name) const;
  const std::string& Str(const std::string& name) const;
  const Json& ToJson() const { return values_; }

 private:
  const Json& At(const std::string& name) const;
  Json values_;
};

class ParamTable {
 public:
  ParamTable& Int(const std::string& name, int64_t def, int64_t min, int64_t max, const std::string& doc);
  ParamTable& Float(const std::string& name, double def, double min, double max, const std::string& doc);
  ParamTable& Bool(const std::string& name, bool def, const std::string& doc);
  ParamTable& Choice(const std::string& name, const std::string& def, std::vector<std::string> choices,
                     const std::string& doc);
  // Free text (an ASCII map, a file name); the scenario checks its content.
  ParamTable& String(const std::string& name, const std::string& def, const std::string& doc);

  // Validates `overrides` (a JSON object, or null for "all defaults") found at JSON pointer `path`.
  Params Resolve(const Json& overrides, const std::string& path) const;
  const std::vector<ParamDef>& defs() const { return defs_; }
  // A plain-text table: name, type, default, range, doc.
  std::string Format(const std::string& indent = "  ") const;

 private:
  ParamTable& Add(ParamDef def);
  std::vector<ParamDef> defs_;
};

}  // namespace infobot::scenarios
