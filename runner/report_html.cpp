// runner/report_html.cpp — see report_html.h.
#include "runner/report_html.h"

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/files.h"
#include "runner/run_files.h"

namespace infobot::runner {

namespace fs = std::filesystem;

namespace {

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// `code`, **strong**, *emphasis* on escaped text (a marker without its partner stays as it is).
std::string Inline(const std::string& text) {
  const std::string s = Escape(text);
  std::string out;
  for (size_t i = 0; i < s.size();) {
    auto span = [&](const std::string& mark, const char* tag) {
      if (s.compare(i, mark.size(), mark) != 0) return false;
      const size_t end = s.find(mark, i + mark.size());
      if (end == std::string::npos || end == i + mark.size()) return false;
      out += std::string("<") + tag + ">" + s.substr(i + mark.size(), end - i - mark.size()) + "</" + tag + ">";
      i = end + mark.size();
      return true;
    };
    if (span("`", "code") || span("**", "strong") || span("*", "em")) continue;
    out += s[i++];
  }
  return out;
}

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cur;
  for (size_t i = 1; i < line.size(); ++i) {  // line[0] is the leading '|'
    if (line[i] == '|') {
      const size_t a = cur.find_first_not_of(' '), b = cur.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : cur.substr(a, b - a + 1));
      cur.clear();
    } else {
      cur += line[i];
    }
  }
  return cells;
}

std::string Table(const std::vector<std::string>& rows) {
  std::string h = "<table>\n";
  for (size_t r = 0; r < rows.size(); ++r) {
    if (r == 1) continue;  // the |---| rule
    const char* tag = r == 0 ? "th" : "td";
    h += "<tr>";
    for (const std::string& c : Cells(rows[r])) h += std::string("<") + tag + ">" + Inline(c) + "</" + tag + ">";
    h += "</tr>\n";
  }
  return h + "</table>\n";
}

std::vector<fs::path> Plots(const fs::path& dir) {
  std::vector<fs::path> pngs;
  std::error_code ec;
  if (!fs::is_directory(dir / "plots", ec)) return pngs;
  for (const auto& e : fs::directory_iterator(dir / "plots", ec))
    if (e.path().extension() == ".png") pngs.push_back(e.path());
  // Evaluation curves first, then the training window's, each alphabetical.
  std::sort(pngs.begin(), pngs.end(), [](const fs::path& a, const fs::path& b) {
    const bool ea = a.filename().string().rfind("eval_", 0) == 0, eb = b.filename().string().rfind("eval_", 0) == 0;
    return ea != eb ? ea : a.filename() < b.filename();
  });
  return pngs;
}

// "variant/seed-k/replay.html" for every run that has one.
std::vector<std::string> Replays(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& v : fs::directory_iterator(dir, ec)) {
    if (!v.is_directory()) continue;
    for (const auto& s : fs::directory_iterator(v.path(), ec))
      if (s.is_directory() && fs::exists(s.path() / "replay.html"))
        out.push_back(v.path().filename().string() + "/" + s.path().filename().string() + "/replay.html");
  }
  std::sort(out.begin(), out.end());
  return out;
}

const char* kHead = R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>%TITLE%</title>
<style>
body { font: 14px/1.45 sans-serif; margin: 16px 24px; color: #222; max-width: 1400px; }
table { border-collapse: collapse; margin: 8px 0 16px; }
td, th { border: 1px solid #ccc; padding: 2px 8px; text-align: left; font-size: 13px; }
th { background: #f0f0f0; }
code { background: #f4f4f4; padding: 0 3px; }
.plots { display: flex; flex-wrap: wrap; gap: 12px; }
figure { margin: 0; border: 1px solid #ddd; padding: 4px; }
figure img { width: 420px; display: block; }
figcaption { font-size: 12px; color: #555; }
</style></head>
<body data-errors="0" data-images="0" data-images-loaded="0">
<script>
window.addEventListener("error", (e) => {
  if (e.target && e.target.tagName === "IMG") return;
  document.body.dataset.errors = String(Number(document.body.dataset.errors) + 1);
}, true);
function loaded() { document.body.dataset.imagesLoaded = String(Number(document.body.dataset.imagesLoaded) + 1); }
</script>
)";

}  // namespace

std::string MarkdownToHtml(const std::string& markdown) {
  std::istringstream in(markdown);
  std::string line, html, para;
  std::vector<std::string> table;
  bool list = false;
  auto flush = [&] {
    if (!para.empty()) html += "<p>" + Inline(para) + "</p>\n", para.clear();
    if (!table.empty()) html += Table(table), table.clear();
    if (list) html += "</ul>\n", list = false;
  };
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '|') {
      if (table.empty()) flush();
      table.push_back(line);
    } else if (line.rfind("- ", 0) == 0) {
      if (!list) flush(), html += "<ul>\n", list = true;
      html += "<li>" + Inline(line.substr(2)) + "</li>\n";
    } else if (!line.empty() && line[0] == '#') {
      flush();
      const size_t level = std::min<size_t>(line.find_first_not_of('#'), 4);
      const std::string tag = "h" + std::to_string(level);
      html += "<" + tag + ">" + Inline(line.substr(std::min(line.size(), level + 1))) + "</" + tag + ">\n";
    } else if (line.find_first_not_of(' ') == std::string::npos) {
      flush();
    } else {
      if (!table.empty() || list) flush();
      para += (para.empty() ? "" : " ") + line;
    }
  }
  flush();
  return html;
}

std::string Base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t v = static_cast<uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<uint8_t>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<uint8_t>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[v & 63] : '=';
  }
  return out;
}

std::string WriteReportHtml(const std::string& dir, const std::string& markdown) {
  const fs::path root(dir);
  std::string page = kHead;
  const std::string title = "infobot report: " + Escape(root.filename().string());
  page.replace(page.find("%TITLE%"), 7, title);
  page += MarkdownToHtml(markdown);
  const auto replays = Replays(root);
  page += "<h2>Replays</h2>\n";
  if (replays.empty()) {
    page += "<p>None yet: <code>infobot replay " + Escape(dir) +
            "/&lt;variant&gt;/seed-&lt;k&gt;/checkpoints/latest.pt</code> writes one beside its run.</p>\n";
  } else {
    page += "<ul>\n";
    for (const std::string& r : replays) page += "<li><a href=\"" + Escape(r) + "\">" + Escape(r) + "</a></li>\n";
    page += "</ul>\n";
  }
  const auto plots = Plots(root);
  page += "<h2>Learning curves</h2>\n";
  if (plots.empty()) page += "<p>No plots (scripts/plot writes them; it needs Debian's python3-matplotlib).</p>\n";
  page += "<div class=\"plots\">\n";
  for (const fs::path& p : plots) {
    page += "<figure><img alt=\"" + Escape(p.stem().string()) + "\" onload=\"loaded()\" src=\"data:image/png;base64," +
            Base64(ReadFile(p.string())) + "\"><figcaption>" + Escape(p.stem().string()) + "</figcaption></figure>\n";
  }
  page += "</div>\n<script>document.body.dataset.images = \"" + std::to_string(plots.size()) +
          "\";</script>\n</body></html>\n";
  const std::string path = (root / "report.html").string();
  WriteFileAtomic(path, page);
  return path;
}

}  // namespace infobot::runner
