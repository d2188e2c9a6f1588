// runner/run_files.cpp — see run_files.h.
#include "runner/run_files.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/error.h"

namespace infobot::runner {

namespace fs = std::filesystem;

void WriteFileAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
    f.flush();
    if (!f) throw RuntimeError("cannot write " + tmp + " (is the folder writable and the disk not full?)");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw RuntimeError("cannot replace " + path + ": " + ec.message());
}

std::string ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw RuntimeError("cannot read " + path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

namespace {

std::string FormatNumber(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

// Keeps the header and the complete rows whose update column is <= keep (a torn last line, from a
// process killed mid-write, has too few cells and is dropped).
void CutCsv(const std::string& path, const std::vector<std::string>& columns, int64_t keep) {
  std::ifstream in(path);
  std::string header, line, out;
  if (!std::getline(in, header)) return;
  const std::vector<std::string> names = SplitCsv(header);
  if (names != columns) throw RuntimeError(path + ": its columns differ from this run's; start over with --force");
  size_t update_col = 0;
  while (update_col < names.size() && names[update_col] != "update") ++update_col;
  out = header + "\n";
  while (std::getline(in, line)) {
    const auto cells = SplitCsv(line);
    if (cells.size() != names.size() || update_col >= cells.size()) break;
    if (std::stoll(cells[update_col]) > keep) break;
    out += line + "\n";
  }
  in.close();
  WriteFileAtomic(path, out);
}

void CutJsonl(const std::string& path, int64_t keep) {
  std::ifstream in(path);
  std::string line, out;
  while (std::getline(in, line)) {
    const Json row = Json::parse(line, nullptr, false);
    if (row.is_discarded() || !row.contains("update") || row["update"].get<int64_t>() > keep) break;
    out += line + "\n";
  }
  in.close();
  WriteFileAtomic(path, out);
}

}  // namespace

MetricsWriter::MetricsWriter(const std::string& dir, std::vector<std::string> columns, int64_t keep_until_update)
    : csv_((fs::path(dir) / "metrics.csv").string()),
      jsonl_((fs::path(dir) / "metrics.jsonl").string()),
      columns_(std::move(columns)) {
  if (keep_until_update >= 0 && fs::exists(csv_)) {
    CutCsv(csv_, columns_, keep_until_update);
    if (fs::exists(jsonl_)) CutJsonl(jsonl_, keep_until_update);
  } else {
    std::string header;
    for (size_t i = 0; i < columns_.size(); ++i) header += (i ? "," : "") + columns_[i];
    WriteFileAtomic(csv_, header + "\n");
    WriteFileAtomic(jsonl_, "");
  }
}

void MetricsWriter::Write(const Json& row) {
  std::string line;
  Json j = Json::object();
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (i) line += ",";
    auto it = row.find(columns_[i]);
    if (it == row.end() || it->is_null()) continue;
    const double v = it->get<double>();
    line += FormatNumber(v);
    if (std::isfinite(v)) j[columns_[i]] = *it;
  }
  std::ofstream c(csv_, std::ios::app);
  c << line << "\n";
  c.flush();
  std::ofstream l(jsonl_, std::ios::app);
  l << j.dump() << "\n";
  l.flush();
  if (!c || !l) throw RuntimeError("cannot append to " + csv_ + " (is the disk full?)");
}

MetricsTable ReadMetricsCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RuntimeError("cannot read " + path);
  MetricsTable t;
  std::string line;
  if (!std::getline(in, line)) return t;
  t.columns = SplitCsv(line);
  while (std::getline(in, line)) {
    const auto cells = SplitCsv(line);
    if (cells.size() != t.columns.size()) break;
    std::vector<double> row;
    for (const auto& c : cells) row.push_back(c.empty() ? std::numeric_limits<double>::quiet_NaN() : std::stod(c));
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace infobot::runner
