// runner/sweep.h — "sweep": one variant's document expanded into the points of its sweep.
//
//   "sweep": {"agent.bonus.beta": [0.1, 0.01], "agent.options.lr": [7e-4, 3e-4]}
//
// Keys are --set paths (SplitSetPath: "a.b.c" or "/a/b/c"), values non-empty lists of numbers,
// booleans or plain strings (letters, digits, '_', '-', '.'). The points are every combination of
// one value per key, at most kMaxSweepPoints. A point is the document without "sweep", each value
// set at its path (objects created on the way, as --set does), "variant" set to
//   <variant>.<last key>-<value>[.<last key>-<value>...]   (keys in the sorted order of their paths)
// ("icm.beta-0.01.lr-0.0003"; numbers in their shortest exact form: 0.0003, 1e-5, 1e20), and
// "sweep_point": {"base": <variant>, "values": {<key as written>: <value>, ...}}. A document
// without a sweep, or with an empty one, is its one point, named <variant>.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/json_reader.h"

namespace infobot::runner {

inline constexpr size_t kMaxSweepPoints = 1000;  // per variant

struct SweepPoint {
  std::string name;   // the variant it runs as
  std::string base;   // the swept variant's name; for a point written out by PlanToJson its
                      // sweep_point's base; without a sweep, `name`
  Json doc;           // what LoadExperiment reads
  std::string where;  // the path that names it in the file: its first sweep key's, else the variant's
  std::vector<std::pair<std::string, std::string>> swept;  // (pointer of a value set, its sweep key's path)
};

// `merged`: the file with the variant's patch applied and "variant" set; `patch` the variant's own
// patch and `vpath` its path (/variants/<name>), which say where a sweep key was written. Refuses
// at the sweep key's path (/sweep/<key> or /variants/<name>/sweep/<key>): a sweep that is not an
// object, a bad path, a path crossing a non-object, an empty list or a non-list, a value that cannot
// be part of a name, two values giving one name, two keys naming one value, too many points.
std::vector<SweepPoint> ExpandSweep(const Json& merged, const std::string& variant, const Json& patch,
                                    const std::string& vpath);

// A sweep value as it appears in point names; "" when it cannot appear in one.
std::string SweepValueName(const Json& v);

// The path of the sweep key that set the value at (or above) `error_path` in this point; nullptr
// when no swept value lies there.
const std::string* SweptKeyAt(const SweepPoint& p, const std::string& error_path);

}  // namespace infobot::runner
