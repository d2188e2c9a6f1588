// tests/runner/report_html_test.cpp — report.html's Markdown conversion, base64 and page contents
// (plots embedded, replays linked, nothing from the network); tests/cli/replay_test.sh opens it in
// a browser.
#include "runner/report_html.h"

#include <catch2/catch.hpp>
#include <filesystem>

#include "core/files.h"
#include "runner/run_files.h"

using namespace infobot;
using namespace infobot::runner;
namespace fs = std::filesystem;

TEST_CASE("report.html: report.md's subset of Markdown becomes HTML, escaped", "[report]") {
  const std::string md =
      "# exp <1>\n\nFinal values, *paper* and `report.csv`\nstill the same paragraph.\n\n"
      "| metric | a & b |\n|---|---|\n| runs | 2 |\n| eval/x | 0.5 ± 0.1 *paper 0.9* |\n\n- one\n- **two**\n";
  const std::string want =
      "<h1>exp &lt;1&gt;</h1>\n"
      "<p>Final values, <em>paper</em> and <code>report.csv</code> still the same paragraph.</p>\n"
      "<table>\n<tr><th>metric</th><th>a &amp; b</th></tr>\n<tr><td>runs</td><td>2</td></tr>\n"
      "<tr><td>eval/x</td><td>0.5 ± 0.1 <em>paper 0.9</em></td></tr>\n</table>\n"
      "<ul>\n<li>one</li>\n<li><strong>two</strong></li>\n</ul>\n";
  CHECK(MarkdownToHtml(md) == want);
  CHECK(MarkdownToHtml("a * b") == "<p>a * b</p>\n");  // a lone marker stays
}

TEST_CASE("report.html: base64 as RFC 4648's test vectors", "[report]") {
  CHECK(Base64("") == "");
  CHECK(Base64("f") == "Zg==");
  CHECK(Base64("fo") == "Zm8=");
  CHECK(Base64("foo") == "Zm9v");
  CHECK(Base64("foob") == "Zm9vYg==");
  CHECK(Base64("fooba") == "Zm9vYmE=");
  CHECK(Base64("foobar") == "Zm9vYmFy");
  CHECK(Base64(std::string("\xff\x00\x10", 3)) == "/wAQ");
}

TEST_CASE("report.html: the plots embedded (evaluation first), each replay linked", "[report]") {
  const fs::path d = fs::temp_directory_path() / "infobot_report_html";
  fs::remove_all(d);
  fs::create_directories(d / "plots");
  fs::create_directories(d / "b" / "seed-1");
  fs::create_directories(d / "a" / "seed-0");
  WriteFileAtomic((d / "plots" / "return.png").string(), "foo");
  WriteFileAtomic((d / "plots" / "eval_train_success.png").string(), "foobar");
  WriteFileAtomic((d / "b" / "seed-1" / "replay.html").string(), "<html></html>");
  const std::string path = WriteReportHtml(d.string(), "# t\n");
  CHECK(path == (d / "report.html").string());
  const std::string page = ReadFile(path);
  const size_t eval = page.find("src=\"data:image/png;base64,Zm9vYmFy\""), train = page.find("base64,Zm9v\"");
  CHECK(eval != std::string::npos);
  CHECK(train != std::string::npos);
  CHECK(eval < train);
  CHECK(page.find("<a href=\"b/seed-1/replay.html\">") != std::string::npos);
  CHECK(page.find("a/seed-0/replay.html") == std::string::npos);
  CHECK(page.find("document.body.dataset.images = \"2\"") != std::string::npos);
  CHECK(page.find("http") == std::string::npos);
  fs::remove_all(d);
}
