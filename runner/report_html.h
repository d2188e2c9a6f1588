// runner/report_html.h — EXPERIMENT_DIR/report.html: the report in one self-contained page.
//
// report.md's text as HTML (its headings, paragraphs, lists and tables, the paper's figures beside
// ours as report.md places them), every learning curve in EXPERIMENT_DIR/plots/ embedded as a
// data: URI (evaluation curves first), and a link to each run's replay.html where `infobot replay`
// wrote one. No network resource; the page reports on <body> how many images it holds and how
// many loaded (data-images, data-images-loaded) and its script errors (data-errors), for the
// browser test (tests/cli/browser_check.py). No LibTorch.
#pragma once

#include <string>

namespace infobot::runner {

// The Markdown subset report.md uses, as HTML: "#" headings, "|" tables (the second row their
// rule), "- " lists, paragraphs; inline `code`, *emphasis* and **strong**; everything escaped.
std::string MarkdownToHtml(const std::string& markdown);

// Standard base64 (RFC 4648, with padding).
std::string Base64(const std::string& bytes);

// Writes dir/report.html atomically from `markdown` (WriteReport's) and dir's plots and replays;
// returns its path. RuntimeError when it cannot be written.
std::string WriteReportHtml(const std::string& dir, const std::string& markdown);

}  // namespace infobot::runner
