// scenarios/params.cpp — see params.h.
#include "scenarios/params.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace infobot::scenarios {

namespace {
std::string Num(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}
int64_t ToInt64(double x) {
  if (x <= static_cast<double>(std::numeric_limits<int64_t>::min())) return std::numeric_limits<int64_t>::min();
  if (x >= static_cast<double>(std::numeric_limits<int64_t>::max())) return std::numeric_limits<int64_t>::max();
  return static_cast<int64_t>(x);
}
}  // namespace

std::string ParamDef::TypeName() const {
  switch (type) {
    case ParamType::kInt: return "int";
    case ParamType::kFloat: return "float";
    case ParamType::kBool: return "bool";
    case ParamType::kChoice: return "choice";
    case ParamType::kString: return "string";
  }
  return "?";
}

std::string ParamDef::RangeText() const {
  switch (type) {
    case ParamType::kInt: return "[" + std::to_string(ToInt64(min)) + ", " + std::to_string(ToInt64(max)) + "]";
    case ParamType::kFloat: return "[" + Num(min) + ", " + Num(max) + "]";
    case ParamType::kBool: return "true | false";
    case ParamType::kChoice: {
      std::string s;
      for (size_t i = 0; i < choices.size(); ++i) s += (i ? " | " : "") + choices[i];
      return s;
    }
    case ParamType::kString: return "text";
  }
  return "";
}

const Json& Params::At(const std::string& name) const {
  auto it = values_.find(name);
  INFOBOT_CHECK(it != values_.end());  // a scenario asked for a parameter it never declared
  return *it;
}
int64_t Params::Int(const std::string& name) const { return At(name).get<int64_t>(); }
double Params::Float(const std::string& name) const { return At(name).get<double>(); }
bool Params::Bool(const std::string& name) const { return At(name).get<bool>(); }
const std::string& Params::Str(const std::string& name) const { return At(name).get_ref<const std::string&>(); }

ParamTable& ParamTable::Add(ParamDef def) {
  for (const auto& d : defs_) INFOBOT_CHECK(d.name != def.name);  // declared twice
  defs_.push_back(std::move(def));
  return *this;
}

ParamTable& ParamTable::Int(const std::string& name, int64_t def, int64_t min, int64_t max, const std::string& doc) {
  INFOBOT_CHECK(min <= def && def <= max);
  ParamDef d;
  d.name = name;
  d.type = ParamType::kInt;
  d.default_value = def;
  d.min = static_cast<double>(min);
  d.max = static_cast<double>(max);
  d.doc = doc;
  return Add(std::move(d));
}

ParamTable& ParamTable::Float(const std::string& name, double def, double min, double max, const std::string& doc) {
  INFOBOT_CHECK(min <= def && def <= max);
  ParamDef d;
  d.name = name;
  d.type = ParamType::kFloat;
  d.default_value = def;
  d.min = min;
  d.max = max;
  d.doc = doc;
  return Add(std::move(d));
}

ParamTable& ParamTable::Bool(const std::string& name, bool def, const std::string& doc) {
  ParamDef d;
  d.name = name;
  d.type = ParamType::kBool;
  d.default_value = def;
  d.doc = doc;
  return Add(std::move(d));
}

ParamTable& ParamTable::Choice(const std::string& name, const std::string& def, std::vector<std::string> choices,
                               const std::string& doc) {
  INFOBOT_CHECK(std::find(choices.begin(), choices.end(), def) != choices.end());
  ParamDef d;
  d.name = name;
  d.type = ParamType::kChoice;
  d.default_value = def;
  d.choices = std::move(choices);
  d.doc = doc;
  return Add(std::move(d));
}

ParamTable& ParamTable::String(const std::string& name, const std::string& def, const std::string& doc) {
  ParamDef d;
  d.name = name;
  d.type = ParamType::kString;
  d.default_value = def;
  d.doc = doc;
  return Add(std::move(d));
}

Params ParamTable::Resolve(const Json& overrides, const std::string& path) const {
  Json out = Json::object();
  const Json empty = Json::object();
  const Json& given = overrides.is_null() ? empty : overrides;
  ObjectReader reader(given, path);
  for (const auto& d : defs_) {
    const std::string p = reader.PathOf(d.name);
    const Json* v = reader.Optional(d.name);
    if (!v) {
      out[d.name] = d.default_value;
      continue;
    }
    switch (d.type) {
      case ParamType::kInt: out[d.name] = ReadInt(*v, p, ToInt64(d.min), ToInt64(d.max)); break;
      case ParamType::kFloat: out[d.name] = ReadFloat(*v, p, d.min, d.max); break;
      case ParamType::kBool: out[d.name] = ReadBool(*v, p); break;
      case ParamType::kChoice: out[d.name] = ReadChoice(*v, p, d.choices); break;
      case ParamType::kString: out[d.name] = ReadString(*v, p); break;
    }
  }
  reader.Finish();
  return Params(std::move(out));
}

std::string ParamTable::Format(const std::string& indent) const {
  size_t wn = 4, wt = 4, wd = 7, wr = 5;
  for (const auto& d : defs_) {
    wn = std::max(wn, d.name.size());
    wt = std::max(wt, d.TypeName().size());
    wd = std::max(wd, d.default_value.dump().size());
    wr = std::max(wr, d.RangeText().size());
  }
  auto pad = [](const std::string& s, size_t w) { return s + std::string(w > s.size() ? w - s.size() : 0, ' '); };
  std::ostringstream s;
  s << indent << pad("name", wn) << "  " << pad("type", wt) << "  " << pad("default", wd) << "  " << pad("range", wr)
    << "  doc\n";
  for (const auto& d : defs_)
    s << indent << pad(d.name, wn) << "  " << pad(d.TypeName(), wt) << "  " << pad(d.default_value.dump(), wd) << "  "
      << pad(d.RangeText(), wr) << "  " << d.doc << "\n";
  return s.str();
}

}  // namespace infobot::scenarios
