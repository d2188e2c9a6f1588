// runner/catalogue.h — what `infobot list` prints: every registered scenario and algorithm with
// its parameter table, as text or as the Markdown page docs/scenarios.md (generated from the
// tables, never edited by hand; tests/cli/docs_test.sh fails when the page is stale).
#pragma once

#include <string>

namespace infobot::runner {

// Scenarios, then algorithms: "name — doc" and the table. `names_only`: the scenario names, one a line.
std::string CatalogueText(bool names_only);
// The whole of docs/scenarios.md.
std::string CatalogueMarkdown();

}  // namespace infobot::runner
