// runner/heatmap.h — decision-state maps: where a trained agent goes and how much its
// bottleneck KL is in each cell of a grid level (the paper's Figure of KL over the maze). The
// statistics and the pictures, without LibTorch; `infobot heatmap CHECKPOINT` (train_run.h) plays
// the episodes and feeds them in.
//
// Files written into the output folder:
//   kl.png, visits.png            per-cell mean KL and visit counts over all evaluated episodes,
//                                 drawn on the level of the first episode (meaningful as a map for
//                                 fixed layouts: tmaze, ascii)
//   episode0_kl.png,              the same for the first episode alone, on its own level (for
//   episode0_visits.png           generated levels: multiroom, findobj, pacman)
//   cells.csv                     x, y, label, visits, mean_kl over all episodes
//   by_label.md                   visits and mean KL per kind of cell ("junction", "corridor",
//                                 "door", ...: Env::CellLabel of the level the agent was in)
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "scenarios/scenario.h"

namespace infobot::runner {

class CellStats {
 public:
  // Records that agent 0 of `env` stands in its current cell with bottleneck KL `kl`. Returns false
  // (and records nothing) when the scenario is not a cell world (Env::AgentCell).
  bool Add(const scenarios::Env& env, double kl);
  int64_t steps() const { return steps_; }
  // Per-cell maps over the bounding box of the cells seen (and at least width x height).
  scenarios::CellMap MeanKl(int width, int height) const;
  scenarios::CellMap Visits(int width, int height) const;
  std::string Csv() const;
  struct LabelRow {
    std::string label;
    int64_t visits = 0;
    double mean_kl = 0;
  };
  std::vector<LabelRow> ByLabel() const;  // most visited first
  std::string ByLabelMarkdown() const;

 private:
  struct Acc {
    int64_t visits = 0;
    double kl = 0;
    std::string label;  // of the last level seen there
  };
  std::map<std::pair<int, int>, Acc> cells_;  // (y, x)
  std::map<std::string, Acc> labels_;
  int64_t steps_ = 0;
};

struct HeatmapOptions {
  std::string out_dir;
  int size = 480;      // image side in pixels
  bool force = false;  // overwrite an earlier heatmap in out_dir
};

// Refuses (ConfigError at "--out") when out_dir already holds a heatmap and !force; creates it.
void PrepareHeatmapDir(const HeatmapOptions& o);
// Writes the files listed above. `level` is an environment holding the first episode's level
// (restored from its saved state); returns the paths written.
std::vector<std::string> WriteHeatmap(const scenarios::Env& level, const CellStats& all, const CellStats& first,
                                      const HeatmapOptions& o);

}  // namespace infobot::runner
