// runner/heatmap.cpp — see heatmap.h.
#include "runner/heatmap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "render/canvas.h"
#include "core/error.h"
#include "runner/run_files.h"

namespace infobot::runner {

namespace fs = std::filesystem;

bool CellStats::Add(const scenarios::Env& env, double kl) {
  int x = 0, y = 0;
  if (!env.AgentCell(0, &x, &y)) return false;
  Acc& c = cells_[{y, x}];
  ++c.visits;
  c.kl += kl;
  c.label = env.CellLabel(x, y);
  Acc& l = labels_[c.label];
  ++l.visits;
  l.kl += kl;
  ++steps_;
  return true;
}

scenarios::CellMap CellStats::MeanKl(int width, int height) const {
  scenarios::CellMap m;
  m.width = width, m.height = height;
  for (const auto& [yx, c] : cells_) m.width = std::max(m.width, yx.second + 1), m.height = std::max(m.height, yx.first + 1);
  m.value.assign(static_cast<size_t>(m.width) * m.height, NAN);
  for (const auto& [yx, c] : cells_)
    if (yx.first >= 0 && yx.second >= 0)
      m.value[static_cast<size_t>(yx.first) * m.width + yx.second] = c.kl / static_cast<double>(c.visits);
  m.title = "mean KL (nats) per cell";
  return m;
}

scenarios::CellMap CellStats::Visits(int width, int height) const {
  scenarios::CellMap m = MeanKl(width, height);
  std::fill(m.value.begin(), m.value.end(), NAN);
  for (const auto& [yx, c] : cells_)
    if (yx.first >= 0 && yx.second >= 0)
      m.value[static_cast<size_t>(yx.first) * m.width + yx.second] = static_cast<double>(c.visits);
  m.title = "visits per cell";
  return m;
}

std::string CellStats::Csv() const {
  std::ostringstream s;
  s << "x,y,label,visits,mean_kl\n";
  for (const auto& [yx, c] : cells_)
    s << yx.second << "," << yx.first << "," << c.label << "," << c.visits << ","
      << c.kl / static_cast<double>(c.visits) << "\n";
  return s.str();
}

std::vector<CellStats::LabelRow> CellStats::ByLabel() const {
  std::vector<LabelRow> rows;
  for (const auto& [label, c] : labels_) rows.push_back({label, c.visits, c.kl / static_cast<double>(c.visits)});
  std::sort(rows.begin(), rows.end(), [](const LabelRow& a, const LabelRow& b) { return a.visits > b.visits; });
  return rows;
}

std::string CellStats::ByLabelMarkdown() const {
  std::ostringstream s;
  s << "| cell | visits | share | mean KL (nats) |\n| --- | --- | --- | --- |\n";
  char line[200];
  for (const LabelRow& r : ByLabel()) {
    std::snprintf(line, sizeof line, "| %s | %lld | %.3f | %.4g |\n", r.label.empty() ? "(unnamed)" : r.label.c_str(),
                  static_cast<long long>(r.visits), static_cast<double>(r.visits) / std::max<int64_t>(steps_, 1),
                  r.mean_kl);
    s << line;
  }
  return s.str();
}

void PrepareHeatmapDir(const HeatmapOptions& o) {
  const fs::path csv = fs::path(o.out_dir) / "cells.csv";
  if (!o.force && fs::exists(csv))
    throw ConfigError("--out", o.out_dir + " already holds a heatmap (cells.csv); pass --force to overwrite it");
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) throw RuntimeError("cannot create " + o.out_dir + ": " + ec.message());
}

std::vector<std::string> WriteHeatmap(const scenarios::Env& level, const CellStats& all, const CellStats& first,
                                      const HeatmapOptions& o) {
  std::vector<std::string> written;
  auto png = [&](const scenarios::CellMap& map, const std::string& name) {
    render::Canvas canvas(o.size, o.size);
    if (!level.RenderCellMap(canvas, map))
      throw RuntimeError("this scenario cannot draw cell maps (Env::RenderCellMap); cells.csv has the numbers");
    const std::string path = (fs::path(o.out_dir) / name).string();
    canvas.WritePng(path);
    written.push_back(path);
  };
  const scenarios::CellMap kl = all.MeanKl(0, 0);
  png(kl, "kl.png");
  png(all.Visits(kl.width, kl.height), "visits.png");
  const scenarios::CellMap kl0 = first.MeanKl(0, 0);
  png(kl0, "episode0_kl.png");
  png(first.Visits(kl0.width, kl0.height), "episode0_visits.png");
  const std::string csv = (fs::path(o.out_dir) / "cells.csv").string();
  WriteFileAtomic(csv, all.Csv());
  written.push_back(csv);
  const std::string md = (fs::path(o.out_dir) / "by_label.md").string();
  WriteFileAtomic(md, all.ByLabelMarkdown());
  written.push_back(md);
  return written;
}

}  // namespace infobot::runner
