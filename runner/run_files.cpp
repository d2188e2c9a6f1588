// runner/run_files.cpp — see run_files.h.
#include "runner/run_files.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include "core/error.h"

namespace infobot::runner {

namespace fs = std::filesystem;

std::string ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw RuntimeError("cannot read " + path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

RunLock::RunLock(const std::string& run_dir) {
  const std::string path = (fs::path(run_dir) / ".lock").string();
  fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw RuntimeError("cannot create " + path + ": " + std::strerror(errno));
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    close(fd_);
    fd_ = -1;
    throw RuntimeError(run_dir + " is being trained by another process right now (it holds " + path +
                       "); wait for it, or stop it first");
  }
}

RunLock::~RunLock() {
  if (fd_ >= 0) close(fd_);  // releases the flock
}

bool RunLock::Held(const std::string& run_dir) {
  const std::string path = (fs::path(run_dir) / ".lock").string();
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  close(fd);
  return held;
}

Json ReadSummary(const std::string& path) {
  const Json s = ParseJson(ReadFile(path), path);
  auto bad = [&path](const std::string& what) {
    throw RuntimeError(path + ": " + what + " (a damaged summary; rerun the run with --resume or --force)");
  };
  if (!s.is_object()) bad("expected a JSON object, got " + DescribeValue(s));
  if (s.contains("status") && !s["status"].is_string()) bad("\"status\" is " + DescribeValue(s["status"]) + ", not a string");
  for (const char* k : {"env_steps", "updates"})
    if (s.contains(k) && !(s[k].is_number_integer() && s[k].get<int64_t>() >= 0))
      bad(std::string("\"") + k + "\" is " + DescribeValue(s[k]) + ", not a count");
  if (s.contains("wall_seconds") && !s["wall_seconds"].is_number())
    bad("\"wall_seconds\" is " + DescribeValue(s["wall_seconds"]) + ", not a number");
  if (s.contains("final")) {
    if (!s["final"].is_object()) bad("\"final\" is " + DescribeValue(s["final"]) + ", not an object");
    for (auto it = s["final"].begin(); it != s["final"].end(); ++it)
      if (!it.value().is_number() && !it.value().is_null())
        bad("final \"" + it.key() + "\" is " + DescribeValue(it.value()) + ", not a number");
  }
  return s;
}

void MarkRunFailed(const std::string& run_dir, const std::string& why) {
  const std::string path = (fs::path(run_dir) / "summary.json").string();
  Json s = Json::object();
  try {
    if (fs::exists(path)) s = ReadSummary(path);
  } catch (const std::exception&) {
  }
  if (!s.is_object()) s = Json::object();
  s["status"] = "failed";
  s["error"] = why;
  try {
    WriteFileAtomic(path, s.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::cerr << "infobot: " << e.what() << "\n";
  }
}

int64_t MetricsRows(const std::string& run_dir) {
  std::ifstream in((fs::path(run_dir) / "metrics.csv").string());
  std::string line;
  int64_t rows = -1;  // the header
  while (std::getline(in, line)) rows += !line.empty();
  return std::max<int64_t>(rows, 0);
}

double WallSecondsAt(const std::string& run_dir, int64_t update) {
  std::ifstream in((fs::path(run_dir) / "metrics.jsonl").string());
  std::string line;
  double wall = 0;
  while (std::getline(in, line)) {
    const Json row = Json::parse(line, nullptr, false);
    if (row.is_discarded() || !row.is_object() || !row.contains("update") || !row["update"].is_number_integer() ||
        row["update"].get<int64_t>() > update)
      break;
    if (row.contains("wall_seconds") && row["wall_seconds"].is_number()) {
      const double w = row["wall_seconds"].get<double>();
      if (w >= 0 && w < 1e12) wall = w;
    }
  }
  return wall;
}

std::string RunStatus(const std::string& run_dir) {
  const std::string path = (fs::path(run_dir) / "summary.json").string();
  if (!fs::exists(path)) return "";
  const Json s = ReadSummary(path);
  const std::string status = s.value("status", "no status");
  if (status == "running" && !RunLock::Held(run_dir)) return "interrupted (killed?)";
  return status;
}

namespace {

// A metrics cell as a number ("nan", "inf" and "-inf" included, as FormatNumber writes them);
// anything else is a RuntimeError naming the file, line and column.
double ParseCell(const std::string& cell, const std::string& path, int line, const std::string& column) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(cell.c_str(), &end);
  if (cell.empty() || end != cell.c_str() + cell.size() || (errno == ERANGE && std::abs(v) == HUGE_VAL))
    throw RuntimeError(path + ":" + std::to_string(line) + ": the " + column + " cell \"" + cell.substr(0, 40) +
                       "\" is not a number (a damaged metrics file; start over with --force)");
  return v;
}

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

size_t ColumnIndex(const std::vector<std::string>& names, const std::string& name) {
  size_t k = 0;
  while (k < names.size() && names[k] != name) ++k;
  return k;
}

// Keeps the header and the complete rows whose update column is <= keep (a torn last line, from a
// process killed mid-write, has too few cells and is dropped). Returns the last kept row's step
// (-1 without a kept row or a step).
int64_t CutCsv(const std::string& path, const std::vector<std::string>& columns, int64_t keep) {
  std::ifstream in(path);
  std::string header, line, out;
  if (!std::getline(in, header)) return -1;
  const std::vector<std::string> names = SplitCsv(header);
  if (names != columns) throw RuntimeError(path + ": its columns differ from this run's; start over with --force");
  const size_t update_col = ColumnIndex(names, "update"), step_col = ColumnIndex(names, "step");
  out = header + "\n";
  int line_no = 1;
  int64_t last_step = -1;
  while (std::getline(in, line)) {
    ++line_no;
    const auto cells = SplitCsv(line);
    if (cells.size() != names.size() || update_col >= cells.size()) break;
    if (ParseCell(cells[update_col], path, line_no, "update") > static_cast<double>(keep)) break;
    out += line + "\n";
    if (step_col < cells.size() && !cells[step_col].empty()) {
      const double step = ParseCell(cells[step_col], path, line_no, "step");
      if (step >= 0 && step < 9e18) last_step = static_cast<int64_t>(step);
    }
  }
  in.close();
  WriteFileAtomic(path, out);
  return last_step;
}

void CutJsonl(const std::string& path, int64_t keep) {
  std::ifstream in(path);
  std::string line, out;
  while (std::getline(in, line)) {
    const Json row = Json::parse(line, nullptr, false);
    if (row.is_discarded() || !row.is_object() || !row.contains("update") || !row["update"].is_number_integer() ||
        row["update"].get<int64_t>() > keep)
      break;
    out += line + "\n";
  }
  in.close();
  WriteFileAtomic(path, out);
}

// Removes the events files in `dir` (a run started afresh).
void RemoveEventsFiles(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!tensorboard::IsEventsFileName(entry.path().filename().string())) continue;
    if (!fs::remove(entry.path(), ec) && ec)
      throw RuntimeError("cannot remove " + entry.path().string() + ": " + ec.message());
  }
}

}  // namespace

MetricsWriter::MetricsWriter(const std::string& dir, std::vector<std::string> columns, int64_t keep_until_update)
    : csv_((fs::path(dir) / "metrics.csv").string()),
      jsonl_((fs::path(dir) / "metrics.jsonl").string()),
      columns_(std::move(columns)) {
  const std::string tb_dir = (fs::path(dir) / "tb").string();
  const bool resumed = keep_until_update >= 0 && fs::exists(csv_);
  int64_t last_step = -1;
  if (resumed) {
    last_step = CutCsv(csv_, columns_, keep_until_update);
    if (fs::exists(jsonl_)) CutJsonl(jsonl_, keep_until_update);
  } else {
    std::string header;
    for (size_t i = 0; i < columns_.size(); ++i) header += (i ? "," : "") + columns_[i];
    WriteFileAtomic(csv_, header + "\n");
    WriteFileAtomic(jsonl_, "");
    RemoveEventsFiles(tb_dir);
  }
  tb_ = std::make_unique<tensorboard::EventsWriter>(tb_dir);
  // TensorBoard reads every events file of the folder, oldest name first, so the older files'
  // rows past the checkpoint, which this run writes again, would show twice. Its event accumulator
  // (tensorboard/backend/event_processing/event_accumulator.py, _CheckForRestartAndMaybePurge and
  // _Purge) drops, on a SessionLog START in a file whose file_version is >= 2, every event seen so
  // far whose step is not smaller than the START's (it keeps `x.step < event.step`). The START is
  // therefore at the step after the last kept row: the kept rows stay, the cut ones go. (The Rust
  // data server reaches the same view without it: a tag's new value at step s preempts that tag's
  // values at steps >= s, tensorboard/data/server/reservoir.rs.)
  if (resumed) tb_->Write(tensorboard::SessionStartEvent(tensorboard::UnixSeconds(), last_step + 1));
}

void MetricsWriter::Write(const Json& row) {
  std::string line;
  Json j = Json::object();
  std::vector<tensorboard::Scalar> scalars;
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (i) line += ",";
    auto it = row.find(columns_[i]);
    if (it == row.end() || it->is_null()) continue;
    const double v = it->get<double>();
    line += FormatNumber(v);
    if (!std::isfinite(v)) continue;
    j[columns_[i]] = *it;
    if (columns_[i] != "step") scalars.push_back({columns_[i], static_cast<float>(v)});
  }
  std::ofstream c(csv_, std::ios::app);
  c << line << "\n";
  c.flush();
  std::ofstream l(jsonl_, std::ios::app);
  l << j.dump() << "\n";
  l.flush();
  if (!c || !l) throw RuntimeError("cannot append to " + csv_ + " (is the disk full?)");
  const auto step = row.find("step");
  const int64_t s = step != row.end() && step->is_number() ? step->get<int64_t>() : 0;
  tb_->Write(tensorboard::ScalarsEvent(tensorboard::UnixSeconds(), s, scalars));
}

MetricsTable ReadMetricsCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RuntimeError("cannot read " + path);
  MetricsTable t;
  std::string line;
  if (!std::getline(in, line)) return t;
  t.columns = SplitCsv(line);
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    const auto cells = SplitCsv(line);
    if (cells.size() != t.columns.size()) break;
    std::vector<double> row;
    for (size_t k = 0; k < cells.size(); ++k)
      row.push_back(cells[k].empty() ? std::numeric_limits<double>::quiet_NaN()
                                     : ParseCell(cells[k], path, line_no, t.columns[k]));
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace infobot::runner
