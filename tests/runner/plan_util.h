// tests/runner/plan_util.h — what the experiment and sweep tests share: the message LoadPlan
// refuses a document with.
#pragma once

#include <string>

#include "core/error.h"
#include "runner/experiment.h"

namespace infobot::testing {

// The ConfigError LoadPlan throws for `text` (read as "p.json"), or "no error".
inline std::string PlanError(const std::string& text, const runner::PlanOptions& o = {}) {
  try {
    runner::LoadPlan(ParseJson(text, "p.json"), o);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace infobot::testing
