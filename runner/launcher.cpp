// runner/launcher.cpp — see launcher.h.
#include "runner/launcher.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "runner/process.h"
#include "runner/report.h"
#include "runner/report_html.h"
#include "runner/run_files.h"

namespace infobot::runner {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kMaxJobs = 256;
volatile sig_atomic_t g_interrupted = 0;
volatile pid_t g_children[kMaxJobs];

// SIGINT and SIGTERM: no new job starts, and every running job gets SIGINT.
void OnSignal(int) {
  g_interrupted = 1;
  for (int i = 0; i < kMaxJobs; ++i)
    if (g_children[i] > 0) kill(g_children[i], SIGINT);
}

struct Run {
  std::string variant;
  uint64_t seed = 0;
  std::string dir;
  Json config;
  // live state
  pid_t pid = -1;
  int fd = -1;
  std::string buffer;
  int64_t steps = 0, total = 0;
  double sps = 0, ret = std::nan("");
  std::string status = "pending";  // pending | running | complete | interrupted | failed | skipped
  Clock::time_point started;
  double seconds = 0;
};

// "<variant>/seed-<k>".
std::string Label(const Run& r) { return r.variant + "/seed-" + std::to_string(r.seed); }

// One progress line: share done, steps, steps per second, time left, latest return.
std::string Progress(const Run& r) {
  char buf[256];
  const double frac = r.total > 0 ? static_cast<double>(r.steps) / r.total : 0.0;
  const double eta = r.sps > 0 ? (r.total - r.steps) / r.sps : std::nan("");
  std::snprintf(buf, sizeof(buf), "%-28s %3.0f%%  %lld/%lld steps  %7.0f sps  ETA %5s  return %s", Label(r).c_str(),
                100 * frac, static_cast<long long>(r.steps), static_cast<long long>(r.total), r.sps,
                std::isnan(eta) ? "-" : (std::to_string(static_cast<int>(eta)) + "s").c_str(),
                std::isnan(r.ret) ? "-" : std::to_string(r.ret).c_str());
  return buf;
}

// Starts `infobot train RUN_DIR` for the run: its stdout (progress lines) on a pipe, its stderr
// appended to the run's log.txt.
void Spawn(Run& r, const LaunchOptions& o, bool resume) {
  int fds[2];
  if (pipe(fds) != 0) throw RuntimeError(std::string("cannot create a pipe: ") + std::strerror(errno));
  const std::string log = (fs::path(r.dir) / "log.txt").string();
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw RuntimeError(std::string("cannot start a job: ") + std::strerror(errno));
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(1);
    dup2(fds[1], 1);
    close(fds[0]);
    close(fds[1]);
    const int lf = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (lf >= 0) {
      dup2(lf, 2);
      close(lf);
    }
    setenv("OPENBLAS_NUM_THREADS", "1", 1);
    setenv("OMP_NUM_THREADS", "1", 1);
    std::vector<const char*> argv = {"infobot", "train", r.dir.c_str()};
    if (resume) argv.push_back("--resume");
    argv.push_back(nullptr);
    execv(o.self_exe.c_str(), const_cast<char* const*>(argv.data()));
    std::fprintf(stderr, "cannot run %s: %s\n", o.self_exe.c_str(), std::strerror(errno));
    _exit(127);
  }
  close(fds[1]);
  fcntl(fds[0], F_SETFL, O_NONBLOCK);
  r.pid = pid;
  r.fd = fds[0];
  r.status = "running";
  r.started = Clock::now();
  r.total = r.config["budget"]["env_steps"].get<int64_t>();
}

// Reads what a job printed; true at end of file.
bool Drain(Run& r) {
  char buf[4096];
  for (;;) {
    const ssize_t n = read(r.fd, buf, sizeof(buf));
    if (n > 0) {
      r.buffer.append(buf, static_cast<size_t>(n));
      continue;
    }
    if (n == 0) return true;
    return false;  // EAGAIN
  }
}

// Takes the complete lines out of the buffer; a progress line ("P steps total sps return") updates the run.
void ParseLines(Run& r) {
  size_t nl;
  while ((nl = r.buffer.find('\n')) != std::string::npos) {
    std::istringstream line(r.buffer.substr(0, nl));
    r.buffer.erase(0, nl + 1);
    std::string tag, ret;
    line >> tag;
    if (tag != "P") continue;
    line >> r.steps >> r.total >> r.sps >> ret;
    try {
      r.ret = std::stod(ret);
    } catch (...) {
      r.ret = std::nan("");
    }
  }
}

// The last line of a file, trailing newlines ignored ("" when it cannot be read).
std::string LastLine(const std::string& path) {
  std::string text;
  try {
    text = ReadFile(path);
  } catch (...) {
    return "";
  }
  while (!text.empty() && text.back() == '\n') text.pop_back();
  const size_t nl = text.rfind('\n');
  return nl == std::string::npos ? text : text.substr(nl + 1);
}

// One run per variant and seed, in runs/<experiment>/<variant>/seed-<k>/, with its config.
std::vector<Run> ExpandRuns(const Plan& plan, const fs::path& root, const LaunchOptions& o) {
  std::vector<Run> runs;
  for (const Experiment& e : plan.variants)
    for (uint64_t seed : e.seeds) {
      Run r;
      r.variant = e.variant;
      r.seed = seed;
      r.dir = (root / e.variant / ("seed-" + std::to_string(seed))).string();
      r.config = e.RunConfig(seed);
      if (!o.out.empty()) r.config["output"] = o.out;
      runs.push_back(std::move(r));
    }
  return runs;
}

// Refuses, before anything is touched, existing run folders without --resume or --force, and under
// --resume a config.json that differs from the experiment as it is now.
void CheckRunFolders(const std::vector<Run>& runs, const LaunchOptions& o) {
  std::vector<std::string> existing;
  for (const Run& r : runs) {
    if (!fs::exists(r.dir)) continue;
    if (o.force) continue;
    if (!o.resume) {
      const std::string status = RunStatus(r.dir);
      existing.push_back(r.dir + (status.empty() ? "" : " (" + status + ")"));
      continue;
    }
    const std::string cfg = (fs::path(r.dir) / "config.json").string();
    if (!fs::exists(cfg)) continue;  // an empty folder from an aborted start: fill it
    const Json old = ParseJson(ReadFile(cfg), cfg);
    if (old != r.config) {
      const Json diff = Json::diff(old, r.config);
      const std::string where = diff.empty() ? "" : diff[0].value("path", "");
      throw ConfigError("--resume", cfg + " differs from the experiment as it is now (first at " + where +
                                        "); start over with --force, or run it into another --out");
    }
  }
  if (!existing.empty())
    throw ConfigError("--out", std::to_string(existing.size()) + " run folder(s) already exist (" + existing.front() +
                                   (existing.size() > 1 ? ", ..." : "") +
                                   "); pass --resume to continue them or --force to start them over");
}

// Creates the run folders (emptied first under --force) with their config.json; under --resume a
// run whose summary.json says complete is marked skipped.
void PrepareRunFolders(std::vector<Run>& runs, const LaunchOptions& o) {
  for (Run& r : runs) {
    std::error_code ec;
    if (o.force) fs::remove_all(r.dir, ec);
    fs::create_directories(r.dir, ec);
    if (ec) throw RuntimeError("cannot create the run folder " + r.dir + ": " + ec.message());
    const std::string cfg = (fs::path(r.dir) / "config.json").string();
    if (!fs::exists(cfg)) WriteFileAtomic(cfg, r.config.dump(2) + "\n");
    const std::string summary = (fs::path(r.dir) / "summary.json").string();
    if (o.resume && fs::exists(summary)) {
      const Json s = ReadSummary(summary);
      if (s.value("status", "") == "complete") r.status = "skipped";
    }
  }
}

// Jobs at a time: --jobs, else the number of cores; at most kMaxJobs.
int JobCount(const LaunchOptions& o) {
  const int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::min(jobs, kMaxJobs);
}

// The child table's slot holding `pid` (0: a free slot); -1 when none does.
int SlotOf(pid_t pid) {
  for (int i = 0; i < kMaxJobs; ++i)
    if (g_children[i] == pid) return i;
  return -1;
}

// The running jobs' progress lines on stderr: redrawn in place on a terminal, every 10 s otherwise.
class LiveLines {
 public:
  // Erases the lines drawn last time (terminal only).
  void Clear() {
    if (!tty_ || drawn_ == 0) return;
    std::cerr << "\033[" << drawn_ << "A";
    for (int k = 0; k < drawn_; ++k) std::cerr << "\r\033[K\n";
    std::cerr << "\033[" << drawn_ << "A";
    drawn_ = 0;
  }

  // Shows one line per running job (on a terminal in place of the last ones) and flushes stderr.
  void Show(const std::vector<Run>& runs) {
    std::vector<const Run*> live;
    for (const Run& r : runs)
      if (r.status == "running") live.push_back(&r);
    if (tty_) {
      Clear();
      for (const Run* r : live) std::cerr << Progress(*r) << "\n";
      drawn_ = static_cast<int>(live.size());
    } else if (std::chrono::duration<double>(Clock::now() - last_plain_).count() > 10) {
      for (const Run* r : live) std::cerr << Progress(*r) << "\n";
      last_plain_ = Clock::now();
    }
    std::cerr.flush();
  }

 private:
  const bool tty_ = isatty(2);
  int drawn_ = 0;
  Clock::time_point last_plain_ = Clock::now();
};

// Starts the next runs (skipping complete ones) while fewer than `jobs` run and no signal came.
void StartJobs(std::vector<Run>& runs, size_t& next, int& running, int jobs, const LaunchOptions& o) {
  while (!g_interrupted && running < jobs && next < runs.size()) {
    Run& r = runs[next++];
    if (r.status == "skipped") continue;
    Spawn(r, o, o.resume);
    g_children[SlotOf(0)] = r.pid;
    ++running;
  }
}

// Collects a job whose output ended: its exit status becomes its status, printed with its last
// progress (and, when it failed, the last line of its log).
void ReapJob(Run& r, LiveLines& lines) {
  close(r.fd);
  r.fd = -1;
  int st = 0;
  waitpid(r.pid, &st, 0);
  g_children[SlotOf(r.pid)] = 0;
  r.seconds = std::chrono::duration<double>(Clock::now() - r.started).count();
  const bool signalled = WIFSIGNALED(st);
  const int code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  r.status = code == 0 ? "complete" : (code == 130 && !signalled ? "interrupted" : "failed");
  lines.Clear();
  std::cerr << Progress(r) << "  " << r.status << "\n";
  if (signalled) {  // it could not say why itself: the summary still says "running"
    const char* abbrev = sigabbrev_np(WTERMSIG(st));
    const std::string why = "killed by signal SIG" + std::string(abbrev ? abbrev : std::to_string(WTERMSIG(st)).c_str());
    std::cerr << "  " << Label(r) << " failed: " << why << "\n";
    MarkRunFailed(r.dir, why);
  } else if (r.status == "failed") {
    const std::string why = LastLine((fs::path(r.dir) / "log.txt").string());
    std::cerr << "  " << Label(r) << " failed (exit " << code << "): " << why << "\n";
  }
}

// Waits up to 250 ms for the running jobs' output, reads their progress, and reaps those that ended.
void PollJobs(std::vector<Run>& runs, int& running, LiveLines& lines) {
  std::vector<pollfd> fds;
  std::vector<Run*> who;
  for (Run& r : runs)
    if (r.status == "running" && r.fd >= 0) {
      fds.push_back({r.fd, POLLIN, 0});
      who.push_back(&r);
    }
  poll(fds.data(), fds.size(), 250);
  for (Run* r : who) {
    const bool eof = Drain(*r);
    ParseLines(*r);
    if (!eof) continue;
    ReapJob(*r, lines);
    --running;
  }
}

// Runs the jobs `jobs` at a time with live progress until all have ended, or, after SIGINT or
// SIGTERM (passed on to every job), until the running ones have; restores the signal handlers.
void SuperviseRuns(std::vector<Run>& runs, const LaunchOptions& o, int jobs) {
  for (int i = 0; i < kMaxJobs; ++i) g_children[i] = 0;
  g_interrupted = 0;
  struct sigaction sa = {}, old_int = {}, old_term = {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);

  size_t next = 0;
  int running = 0;
  LiveLines lines;
  for (;;) {
    StartJobs(runs, next, running, jobs, o);
    if (running == 0 && (next >= runs.size() || g_interrupted)) break;
    PollJobs(runs, running, lines);
    lines.Show(runs);
  }
  lines.Clear();
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
}

// How the runs ended, as counted by the summary table (pending counts as interrupted).
struct Tally {
  int failed = 0, interrupted = 0, complete = 0;
};

// The summary table's metrics column from a summary.json: its final "eval/..." values (lengths
// left out); sets *ret to its final return when it has one.
std::string FinalMetrics(const Json& s, double* ret) {
  std::string metrics;
  if (s.is_object() && s.contains("final")) {
    for (auto it = s["final"].begin(); it != s["final"].end(); ++it) {
      if (it.key() == "return") *ret = it.value().get<double>();
      if (it.key().rfind("eval/", 0) == 0 && it.key().find("/length") == std::string::npos) {
        char b[96];
        std::snprintf(b, sizeof(b), "%s%s %.4g", metrics.empty() ? "" : ", ", it.key().c_str(),
                      it.value().get<double>());
        metrics += b;
      }
    }
  }
  return metrics;
}

// Prints the summary table (one line per run: status, env steps, return, final metrics) and
// returns how many runs failed, were interrupted and are complete.
Tally PrintSummaryTable(const std::vector<Run>& runs, std::ostream& out) {
  out << "\n" << std::left;
  char line[512];
  std::snprintf(line, sizeof(line), "%-28s %-12s %12s %12s  %s\n", "run", "status", "env steps", "return",
                "final metrics");
  out << line;
  Tally t;
  for (const Run& r : runs) {
    Json s;
    const std::string summary = (fs::path(r.dir) / "summary.json").string();
    if (fs::exists(summary)) s = ReadSummary(summary);
    const std::string status = r.status == "skipped" ? "complete" : r.status;
    t.failed += status == "failed";
    t.interrupted += status == "interrupted" || status == "pending";
    t.complete += status == "complete";
    double ret = std::nan("");
    const std::string metrics = FinalMetrics(s, &ret);
    std::snprintf(line, sizeof(line), "%-28s %-12s %12lld %12s  %s\n", Label(r).c_str(), status.c_str(),
                  static_cast<long long>(s.is_object() ? s.value("env_steps", int64_t{0}) : 0),
                  std::isnan(ret) ? "-" : std::to_string(ret).c_str(), metrics.c_str());
    out << line;
  }
  return t;
}

// `s` quoted for a POSIX shell when it holds anything but [A-Za-z0-9_./=:,+-].
std::string ShellQuote(const std::string& s) {
  const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) || std::strchr("_./=:,+-", c) != nullptr;
  });
  if (plain) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The command that continues exactly the runs of this launch: the same file, variants, seeds,
// output folder, overrides and jobs, with --resume.
std::string ResumeCommand(const std::string& file, const LaunchOptions& o) {
  std::string cmd = "infobot run " + ShellQuote(file);
  for (const std::string& v : o.plan.variants) cmd += " --variant " + ShellQuote(v);
  if (o.plan.seeds > 0) cmd += " --seeds " + std::to_string(o.plan.seeds);
  if (!o.out.empty()) cmd += " --out " + ShellQuote(o.out);
  for (const std::string& s : o.plan.set) cmd += " --set " + ShellQuote(s);
  if (o.jobs > 0) cmd += " --jobs " + std::to_string(o.jobs);
  return cmd + " --resume";
}

// Writes and prints the experiment's report, then draws its plots when the plot script is there.
void ReportAndPlot(const fs::path& root, const LaunchOptions& o, std::ostream& out) {
  const ReportResult rep = WriteReport(root.string());
  out << "\n" << rep.markdown << "\nwrote " << rep.markdown_path << " and " << rep.csv_path << "\n";
  out.flush();
  if (!o.plot_script.empty() && fs::exists(o.plot_script)) {
    if (RunProgram({"/usr/bin/python3", o.plot_script, root.string()}, /*quiet=*/true) == 0)
      out << "plots in " << (root / "plots").string() << "\n";
    else
      out << "plots skipped (scripts/plot needs Debian's python3-matplotlib: scripts/setup installs it)\n";
  }
  out << "wrote " << WriteReportHtml(root.string(), rep.markdown) << " (the tables and plots in one page)\n";
}

}  // namespace

int LaunchExperiment(const std::string& file, const LaunchOptions& o, std::ostream& out) {
  const Plan plan = LoadPlanFile(file, o.plan);
  const fs::path root = fs::path(o.out.empty() ? plan.variants.front().output : o.out) / plan.name;
  std::vector<Run> runs = ExpandRuns(plan, root, o);
  if (o.resume && o.force) throw ConfigError("--resume", "--resume and --force contradict each other; choose one");
  CheckRunFolders(runs, o);  // decide everything before touching anything
  PrepareRunFolders(runs, o);

  const int jobs = JobCount(o);
  out << "experiment " << plan.name << ": " << runs.size() << " run(s) (" << plan.variants.size() << " variant(s)) in "
      << root.string() << ", " << jobs << " at a time\n";
  out.flush();
  SuperviseRuns(runs, o, jobs);

  const Tally t = PrintSummaryTable(runs, out);
  if (t.complete > 0) ReportAndPlot(root, o, out);
  if (g_interrupted || t.interrupted > 0) {
    out << "\ninterrupted: " << t.interrupted << " run(s) did not finish; continue exactly these runs with:\n  "
        << ResumeCommand(file, o) << "\n(each continues from its last checkpoint)\n";
    return 130;
  }
  return t.failed > 0 ? 1 : 0;
}

}  // namespace infobot::runner
