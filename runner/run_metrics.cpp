// runner/run_metrics.cpp — see run_metrics.h.
#include "runner/run_metrics.h"

#include "agents/explore/bonus_specs.h"
#include "runner/run_agent.h"

namespace infobot::runner {

namespace {

// A named value of a list of (name, value) pairs; null when absent.
Json Named(const std::vector<std::pair<std::string, double>>& values, const std::string& name) {
  for (const auto& [n, v] : values)
    if (n == name) return v;
  return Json();
}

}  // namespace

template <class Source>
void RunMetrics::Declare(Producers<Source>* list, std::string name, std::function<Json(const Source&)> get) {
  columns_.push_back(name);
  list->emplace_back(std::move(name), std::move(get));
}

RunMetrics::RunMetrics(const Experiment& e) {
  columns_ = {"step", "update", "wall_seconds", "sps"};
  Declare<UpdateReport>(&update_, "episodes", [](const UpdateReport& s) { return Json(s.stats.episodes); });
  Declare<UpdateReport>(&update_, "return", [](const UpdateReport& s) { return s.window.empty ? Json() : Json(s.window.ret); });
  Declare<UpdateReport>(&update_, "length", [](const UpdateReport& s) { return s.window.empty ? Json() : Json(s.window.length); });
  for (const auto& m : e.scenario->info().metric_names)
    Declare<UpdateReport>(&update_, m, [m](const UpdateReport& s) { return Named(s.window.metrics, m); });
  if (Learns(e)) {
    Declare<UpdateReport>(&update_, "policy_loss", [](const UpdateReport& s) { return Json(s.stats.policy_loss); });
    Declare<UpdateReport>(&update_, "value_loss", [](const UpdateReport& s) { return Json(s.stats.value_loss); });
    Declare<UpdateReport>(&update_, "entropy", [](const UpdateReport& s) { return Json(s.stats.entropy); });
    Declare<UpdateReport>(&update_, "kl", [](const UpdateReport& s) { return Json(s.stats.kl); });
    Declare<UpdateReport>(&update_, "bonus", [](const UpdateReport& s) { return Json(s.stats.bonus); });
  }
  // The statistics the communication setting produces (the gate's, the losses' of comm/), SAC's
  // temperature and the value-buffer goal's choice.
  std::vector<std::string> named;
  if (e.agent.comm.mode == "gate") named.insert(named.end(), {"comm_rate", "message_kl"});
  if (e.agent.comm.mode == "gate" && (e.agent.comm.gate_warmup > 0 || e.agent.comm.tau_warmup > 0))
    named.insert(named.end(), {"gate_open", "gate_tau"});  // the gate's schedule
  const Json& options = e.agent.options.ToJson();
  if (options.is_object() && options.contains("beta_warmup") && options["beta_warmup"].get<double>() > 0)
    named.push_back("beta");  // beta on its schedule
  if (e.agent.comm.signal_coef > 0) named.push_back("utterance_info");
  if (e.agent.comm.kl_cost == "action") named.push_back("action_kl");  // the priced KL(pi(a|s,m) || pi_0(a|s))
  if (e.agent.comm.habit == "learned") named.push_back("habit_distill");
  if (e.agent.comm.predict_goal > 0) named.insert(named.end(), {"goal_prediction", "goal_accuracy"});
  if (e.agent.algorithm == "sac") named.push_back("alpha");  // the learned temperature
  if (e.agent.goal.enabled()) named.insert(named.end(), {"goal_value", "goal_age"});  // the value-buffer goal
  if (const auto* b = agents::FindBonusSpec(e.agent.bonus.type)) {  // the bonus's share and its own statistics
    named.push_back("bonus_share");
    named.insert(named.end(), b->stats.begin(), b->stats.end());
  }
  for (const auto& n : named)
    Declare<UpdateReport>(&update_, n, [n](const UpdateReport& s) { return Named(s.stats.filter_stats, n); });

  for (const auto& es : e.eval_scenarios) {
    const std::string p = "eval/" + es.label + "/";
    auto& list = eval_.emplace_back();
    Declare<EvalReport>(&list, p + "return", [](const EvalReport& r) { return Json(r.result.mean_return); });
    Declare<EvalReport>(&list, p + "length", [](const EvalReport& r) { return Json(r.result.mean_length); });
    if (Learns(e)) Declare<EvalReport>(&list, p + "kl", [](const EvalReport& r) { return Json(r.result.mean_kl); });
    if (MeasuresComm(e, es.scenario))
      for (const std::string n : {"comm_rate", "message_kl"})
        Declare<EvalReport>(&list, p + n, [n](const EvalReport& r) { return Named(r.result.filter_stats, n); });
    if (AnalysesUtterances(e, es.scenario)) {
      Declare<EvalReport>(&list, p + "utterance_entropy",
                          [](const EvalReport& r) { return r.utterances.empty() ? Json() : Json(r.utterances.Entropy()); });
      const auto& labels = es.scenario->info().label_names;
      for (size_t l = 0; l < labels.size(); ++l)
        Declare<EvalReport>(&list, p + "mi_" + labels[l], [l](const EvalReport& r) {
          return r.utterances.empty() ? Json() : Json(r.utterances.MutualInformation(l));
        });
    }
    for (const auto& m : es.scenario->info().metric_names)
      Declare<EvalReport>(&list, p + m, [m](const EvalReport& r) { return Named(r.result.metrics, m); });
  }
}

void RunMetrics::FromUpdate(const UpdateReport& update, Json* row) const {
  for (const auto& [name, get] : update_) (*row)[name] = get(update);
}

void RunMetrics::FromEval(size_t k, const EvalReport& report, Json* row) const {
  for (const auto& [name, get] : eval_[k]) (*row)[name] = get(report);
}

}  // namespace infobot::runner
