// runner/plan.cpp — plans: --set, variants and their sweeps, compare's names, and the plan written
// back as a file; see experiment.h and sweep.h.
#include <algorithm>
#include <map>
#include <set>

#include "runner/experiment.h"
#include "runner/sweep.h"

namespace infobot::runner {

std::vector<std::string> SplitSetPath(const std::string& path, const std::string& where) {
  if (path.empty()) throw ConfigError(where, "has an empty key");
  std::vector<std::string> keys;
  std::string cur;
  const char sep = path[0] == '/' ? '/' : '.';
  for (size_t i = path[0] == '/' ? 1 : 0; i <= path.size(); ++i) {
    if (i == path.size() || path[i] == sep) {
      if (cur.empty()) throw ConfigError(where, "has an empty key");
      keys.push_back(cur);
      cur.clear();
    } else if (sep == '/' && path[i] == '~') {  // a JSON pointer: ~1 is '/', ~0 is '~' (RFC 6901)
      if (i + 1 >= path.size() || (path[i + 1] != '0' && path[i + 1] != '1'))
        throw ConfigError(where, "'~' must be followed by 0 ('~') or 1 ('/') in a JSON pointer");
      cur += path[++i] == '1' ? '/' : '~';
    } else {
      cur += path[i];
    }
  }
  return keys;
}

void SetAtKeys(Json& doc, const std::vector<std::string>& keys, const Json& value, const std::string& where) {
  Json* node = &doc;
  for (size_t k = 0; k < keys.size(); ++k) {
    if (!node->is_object())
      throw ConfigError(where, "'" + keys[k - 1] + "' is " + DescribeValue(*node) + ", not an object");
    if (k + 1 == keys.size()) {
      (*node)[keys[k]] = value;
    } else {
      if (!node->contains(keys[k])) (*node)[keys[k]] = Json::object();
      node = &(*node)[keys[k]];
    }
  }
}

void ApplySet(Json& doc, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set", "expected path=value (e.g. agent.options.lr=0.001), got '" + assignment + "'");
  const std::string path = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  const std::vector<std::string> keys = SplitSetPath(path, "--set " + path);
  Json value;
  try {
    value = Json::parse(text);
  } catch (const Json::exception&) {
    value = text;  // a bare word (or a number beyond double's range): a string, checked by type later
  }
  SetAtKeys(doc, keys, value, "--set " + path);
}

namespace {

// One variant of the file and the points its sweep expands into (one without a sweep).
struct FileVariant {
  std::string name, vpath;
  Json patch;
  std::vector<SweepPoint> points;
};

// The file's variants ("variants" taken out of `doc`), each merged onto the rest and expanded.
std::vector<FileVariant> ExpandVariants(Json& doc, int64_t seeds) {
  Json variants = Json::object();
  if (doc.contains("variants")) {
    variants = doc["variants"];
    doc.erase("variants");
    if (!variants.is_object() || variants.empty())
      throw ConfigError("/variants", "expected an object of named merge patches ({\"baseline\": {...}}), got " +
                                         DescribeValue(variants));
  }
  if (variants.empty())
    variants[doc.contains("variant") && doc["variant"].is_string() ? doc["variant"].get<std::string>()
                                                                   : std::string("default")] = Json::object();
  std::vector<FileVariant> out;
  for (auto it = variants.begin(); it != variants.end(); ++it) {
    FileVariant v{it.key(), JoinPath("/variants", it.key()), it.value(), {}};
    CheckName(v.name, v.vpath);
    if (!v.patch.is_object())
      throw ConfigError(v.vpath, "expected a JSON object (a merge patch), got " + DescribeValue(v.patch));
    Json merged = doc;
    merged.merge_patch(v.patch);
    merged["variant"] = v.name;
    if (seeds > 0) merged["seeds"] = seeds;
    v.points = ExpandSweep(merged, v.name, v.patch, v.vpath);
    out.push_back(std::move(v));
  }
  return out;
}

// How a message names a point: a variant, or a point of a swept one.
std::string Describe(const SweepPoint& p) {
  return p.swept.empty() ? "the variant \"" + p.name + "\"" : "a point of \"" + p.base + "\"";
}

// Refuses two points with one name, and a name that is both a point and the name of another
// variant's points (which --variant and "compare" would read two ways).
void CheckPointNames(const std::vector<FileVariant>& vs) {
  std::map<std::string, const SweepPoint*> names;
  for (const FileVariant& v : vs)
    for (const SweepPoint& p : v.points) {
      const auto [at, fresh] = names.emplace(p.name, &p);
      if (fresh) continue;
      const SweepPoint& q = *at->second;
      throw ConfigError(p.swept.empty() ? q.where : p.where, "\"" + p.name + "\" names two variants, " + Describe(q) +
                                                                 " and " + Describe(p) +
                                                                 "; rename a variant or change the values");
    }
  for (const FileVariant& v : vs)
    for (const SweepPoint& p : v.points) {
      auto at = names.find(p.base);
      if (p.base == p.name || at == names.end()) continue;
      throw ConfigError(at->second->where, "\"" + p.base + "\" is " + Describe(*at->second) +
                                               " and also names the points of \"" + p.base +
                                               "\" (for --variant and \"compare\"); rename one of them");
    }
}

// The names --variant and "compare" accept: every point's, and every swept variant's (sorted).
std::pair<std::vector<std::string>, std::vector<std::string>> Names(const std::vector<FileVariant>& vs) {
  std::set<std::string> points, bases;
  for (const FileVariant& v : vs)
    for (const SweepPoint& p : v.points) {
      points.insert(p.name);
      if (p.base != p.name) bases.insert(p.base);
    }
  return {{points.begin(), points.end()}, {bases.begin(), bases.end()}};
}

bool Selected(const SweepPoint& p, const std::vector<std::string>& wanted) {
  return wanted.empty() || std::find(wanted.begin(), wanted.end(), p.name) != wanted.end() ||
         std::find(wanted.begin(), wanted.end(), p.base) != wanted.end();
}

// "no variant "x"; did you mean "y"? (variants: ...; swept: ...)" for --variant and "compare".
std::string NoVariant(const std::string& name, const std::vector<std::string>& points,
                      const std::vector<std::string>& bases, const std::string& bases_note) {
  std::vector<std::string> all = points;
  all.insert(all.end(), bases.begin(), bases.end());
  const std::string near = ClosestMatch(name, all);
  return "no variant \"" + name + "\"" + (near.empty() ? "" : "; did you mean \"" + near + "\"?") +
         " (variants: " + JoinQuoted(points, ", ") +
         (bases.empty() ? "" : "; swept variants" + bases_note + ": " + JoinQuoted(bases, ", ")) + ")";
}

// LoadExperiment on one point. An error in the variant's own keys is reported at its path in the
// file; an error of a sweep point names the point, and the sweep key when a swept value is at fault.
Experiment LoadPoint(const FileVariant& v, const SweepPoint& p) {
  try {
    return LoadExperiment(p.doc);
  } catch (const ConfigError& e) {
    const std::string* key = SweptKeyAt(p, e.path());
    const std::string note = p.swept.empty() ? ""
                                             : " (in the sweep point \"" + p.name + "\"" +
                                                   (key ? ", the value set by " + *key : std::string()) + ")";
    bool in_patch = false;
    if (!key && !e.path().empty() && e.path()[0] == '/') {
      try {
        in_patch = v.patch.contains(Json::json_pointer(e.path()));
      } catch (const std::exception&) {
      }
    }
    if (in_patch) throw ConfigError(v.vpath + e.path(), e.detail() + note);
    if (!note.empty()) throw ConfigError(e.path(), e.detail() + note);
    throw;
  }
}

// Refuses a "compare" name that is neither a variant of the file nor a swept variant. A file of
// one variant (a run's config.json) is not checked: its pairs name the experiment's other variants.
void CheckCompareNames(const Experiment& e, const FileVariant& v, const std::vector<std::string>& points,
                       const std::vector<std::string>& bases) {
  if (points.size() < 2) return;
  const std::string path = v.patch.contains("compare") ? v.vpath + "/compare" : std::string("/compare");
  for (size_t i = 0; i < e.compare.size(); ++i)
    for (const std::string& name : {e.compare[i].first, e.compare[i].second})
      if (!std::binary_search(points.begin(), points.end(), name) &&
          !std::binary_search(bases.begin(), bases.end(), name))
        throw ConfigError(JoinPath(path, i), NoVariant(name, points, bases, ", each meaning its best point"));
  const std::string& ref = e.efficiency.reference;
  if (!e.efficiency.metric.empty() && !std::binary_search(points.begin(), points.end(), ref))
    throw ConfigError(v.patch.contains("efficiency") ? v.vpath + "/efficiency/reference" : std::string("/efficiency/reference"),
                      NoVariant(ref, points, {}, ""));
}

}  // namespace

Plan LoadPlan(const Json& input, const PlanOptions& o) {
  Json doc = input;
  if (!doc.is_object()) throw ConfigError("", "expected a JSON object, got " + DescribeValue(doc));
  for (const std::string& s : o.set) ApplySet(doc, s);
  const std::vector<FileVariant> vs = ExpandVariants(doc, o.seeds);
  CheckPointNames(vs);
  const auto [points, bases] = Names(vs);
  for (const std::string& v : o.variants)
    if (!std::binary_search(points.begin(), points.end(), v) && !std::binary_search(bases.begin(), bases.end(), v))
      throw ConfigError("--variant", NoVariant(v, points, bases, ", each selecting all its points"));
  Plan plan;
  for (const FileVariant& v : vs)
    for (const SweepPoint& p : v.points) {
      if (!Selected(p, o.variants)) continue;
      plan.variants.push_back(LoadPoint(v, p));
      CheckCompareNames(plan.variants.back(), v, points, bases);
    }
  // Name order, as a JSON object holds them: PlanToJson's file loads back in the same order.
  std::stable_sort(plan.variants.begin(), plan.variants.end(),
                   [](const Experiment& a, const Experiment& b) { return a.variant < b.variant; });
  plan.name = plan.variants.front().name;
  return plan;
}

namespace {
// The JSON merge patch (RFC 7386) that turns `from` into `to`: changed keys, nested objects as
// patches, removed keys as null.
Json MergePatchFrom(const Json& from, const Json& to) {
  if (!from.is_object() || !to.is_object()) return to;
  Json patch = Json::object();
  for (auto it = from.begin(); it != from.end(); ++it)
    if (!to.contains(it.key())) patch[it.key()] = nullptr;
  for (auto it = to.begin(); it != to.end(); ++it) {
    if (!from.contains(it.key()))
      patch[it.key()] = it.value();
    else if (from[it.key()] != it.value())
      patch[it.key()] = from[it.key()].is_object() && it.value().is_object()
                            ? MergePatchFrom(from[it.key()], it.value())
                            : it.value();
  }
  return patch;
}
}  // namespace

Json PlanToJson(const Plan& plan) {
  if (plan.variants.size() == 1) return plan.variants[0].resolved;
  auto base_of = [](const Experiment& e) {
    Json j = e.resolved;
    j.erase("variant");
    return j;
  };
  Json doc = base_of(plan.variants.front());
  Json variants = Json::object();
  for (const Experiment& e : plan.variants) variants[e.variant] = MergePatchFrom(doc, base_of(e));
  doc["variants"] = variants;
  return doc;
}

Plan LoadPlanFile(const std::string& file, const PlanOptions& options) {
  const Json doc = LoadJsonFile(file);
  try {
    return LoadPlan(doc, options);
  } catch (const ConfigError& e) {
    if (!e.path().empty() && e.path().rfind("--", 0) == 0) throw;  // a command-line option, not the file
    throw ConfigError(file + ":" + (e.path().empty() ? std::string("(document root)") : e.path()), e.detail());
  }
}

}  // namespace infobot::runner
