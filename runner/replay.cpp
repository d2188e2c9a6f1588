// runner/replay.cpp — see replay.h.
#include "runner/replay.h"

#include <filesystem>
#include <unordered_map>

#include "core/error.h"
#include "core/files.h"
#include "core/rng.h"
#include "render/canvas.h"

namespace infobot::runner {

namespace fs = std::filesystem;

extern const char* const kReplayPageTemplate;  // replay_page.cpp, generated from assets/replay.html

namespace {

// Distinct drawing commands, each stored once: a grid's walls are the same in every frame.
class CommandTable {
 public:
  Json Frame(const std::vector<std::string>& cmds) {
    Json f = Json::array();
    for (const std::string& c : cmds) {
      auto [it, added] = index_.emplace(c, static_cast<int>(list_.size()));
      if (added) list_.push_back(c);
      f.push_back(it->second);
    }
    return f;
  }
  std::string Text() const {
    std::string s = "[";
    for (size_t k = 0; k < list_.size(); ++k) s += (k ? ",\n" : "") + list_[k];
    return s + "]";
  }

 private:
  std::unordered_map<std::string, int> index_;
  std::vector<std::string> list_;
};

Json AgentsJson(const scenarios::ScenarioInfo& info) {
  Json agents = Json::array();
  for (const auto& a : info.agents) {
    agents.push_back({{"name", a.name},
                      {"discrete", a.discrete_actions.nvec()},
                      {"box", a.continuous_actions.size()},
                      {"utterance", a.utterance_component},
                      {"silent", a.silent_symbol},
                      {"messages", a.message_blocks}});
  }
  return agents;
}

// One step's record: rewards, each agent's choice and distribution, the messages, the labels.
Json StepJson(const scenarios::ScenarioInfo& info, const ActionSource& actor, const std::vector<int32_t>& disc,
              const std::vector<float>& cont, const std::vector<float>& reward, const std::vector<int32_t>& labels) {
  const StepInsight* in = actor.Insight();
  Json s = {{"r", reward}, {"a", Json::array()}, {"msg", Json::array()}};
  for (int a = 0; a < info.num_agents(); ++a) {
    const int nd = info.agents[a].discrete_actions.size(), nc = info.agents[a].continuous_actions.size();
    Json j = {{"d", std::vector<int32_t>(disc.begin() + info.discrete_offset(a),
                                         disc.begin() + info.discrete_offset(a) + nd)},
              {"c", std::vector<float>(cont.begin() + info.continuous_offset(a),
                                       cont.begin() + info.continuous_offset(a) + nc)}};
    if (in && a < static_cast<int>(in->agents.size())) {
      const AgentInsight& ai = in->agents[a];
      j["p"] = ai.probs;
      if (!ai.mean.empty()) j["mean"] = ai.mean, j["std"] = ai.std;
      j["kl"] = ai.kl;
    }
    s["a"].push_back(std::move(j));
  }
  if (in) {
    for (const MessageMark& m : in->messages)
      s["msg"].push_back({{"l", m.listener}, {"s", m.speaker}, {"sym", m.symbol}, {"kl", m.kl}, {"ok", m.delivered}});
  }
  if (!labels.empty()) s["lab"] = labels;
  return s;
}

}  // namespace

std::string RecordReplay(const scenarios::ScenarioPtr& scenario, const ReplayOptions& o, ReplayResult* result) {
  INFOBOT_CHECK(o.actor != nullptr);
  const scenarios::ScenarioInfo& info = scenario->info();
  auto env = scenario->MakeEnv(SeedFor(o.seed, 0));
  std::vector<float> obs(info.obs_size()), goal(info.goal_size()), reward(info.num_agents()),
      metrics(info.metric_names.size());
  std::vector<int32_t> disc(info.discrete_size()), labels(info.label_names.size() * info.num_agents(), -1);
  std::vector<float> cont(info.continuous_size());
  scenarios::EnvIO io;
  io.discrete_actions = disc.data(), io.continuous_actions = cont.data();
  io.obs = obs.data(), io.goal = goal.data(), io.reward = reward.data(), io.metrics = metrics.data();
  io.labels = labels.empty() ? nullptr : labels.data();
  io.delivery = o.actor->Delivery();
  render::Canvas canvas(o.size, o.size);
  std::vector<std::string> cmds;
  canvas.Record(&cmds);
  CommandTable table;
  auto frame = [&] {
    cmds.clear();
    if (!env->Render(canvas))
      throw ConfigError("TARGET", "scenario " + info.name + " has no renderer (Env::Render): nothing to replay");
    return table.Frame(cmds);
  };
  Json episodes = Json::array();
  Json gate = nullptr;  // {"filters", "tau"} of the listener gate the actor reports, if any
  for (int e = 0; e < o.episodes; ++e) {
    env->Reset(io);
    o.actor->EpisodeStart();
    Json ep = {{"frames", Json::array({frame()})}, {"steps", Json::array()}};
    double ret = 0;
    for (int t = 0; t < info.max_episode_steps; ++t) {
      std::fill(labels.begin(), labels.end(), -1);
      o.actor->Act(obs.data(), goal.data(), disc.data(), cont.data());
      const std::vector<int32_t> chosen = disc;
      const std::vector<float> chosen_c = cont;
      const bool terminated = env->Step(io);
      for (float r : reward) ret += r / info.num_agents();
      ep["steps"].push_back(StepJson(info, *o.actor, chosen, chosen_c, reward, labels));
      const StepInsight* in = o.actor->Insight();
      if (in && !in->messages.empty()) gate = {{"filters", in->gated}, {"tau", in->tau}};
      ep["frames"].push_back(frame());
      if (terminated) break;
    }
    const int length = static_cast<int>(ep["steps"].size());
    ep["return"] = ret;
    ep["length"] = length;
    Json m = Json::object();
    for (size_t k = 0; k < metrics.size(); ++k) m[info.metric_names[k]] = metrics[k];
    ep["metrics"] = m;
    episodes.push_back(std::move(ep));
    if (result) result->lengths.push_back(length), result->returns.push_back(ret);
  }
  Json rest = {{"header", o.header},
               {"size", o.size},
               {"actor", o.actor->Name()},
               {"agents", AgentsJson(info)},
               {"labels", {{"names", info.label_names}, {"values", info.label_values}}},
               {"metric_names", info.metric_names},
               {"max_steps", info.max_episode_steps},
               {"gate", gate},
               {"episodes", std::move(episodes)}};
  const std::string tail = rest.dump(-1, ' ', false, Json::error_handler_t::replace);
  return "{\"cmds\":" + table.Text() + "," + tail.substr(1);
}

std::string ReplayPage(const std::string& data) {
  // Every '<' as \u003c (it can only stand inside a JSON string): neither "</script>" nor "<!--"
  // in a config's text can then change how the page's parser reads the data block.
  std::string safe;
  safe.reserve(data.size());
  for (char c : data) {
    if (c == '<')
      safe += "\\u003c";
    else
      safe += c;
  }
  std::string page = kReplayPageTemplate;
  const std::string marker = "/*INFOBOT_REPLAY_DATA*/null";
  const size_t at = page.find(marker);
  INFOBOT_CHECK(at != std::string::npos);
  return page.replace(at, marker.size(), safe);
}

ReplayResult WriteReplay(const scenarios::ScenarioPtr& scenario, const ReplayOptions& o) {
  if (!o.force && fs::exists(o.out_file))
    throw ConfigError("--out", "'" + o.out_file + "' already exists; pass --force to overwrite it or choose another --out");
  ReplayResult r;
  const std::string page = ReplayPage(RecordReplay(scenario, o, &r));
  const fs::path parent = fs::path(o.out_file).parent_path();
  std::error_code ec;
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (ec) throw RuntimeError("cannot create the folder of '" + o.out_file + "': " + ec.message());
  WriteFileAtomic(o.out_file, page);
  r.file = o.out_file;
  r.bytes = page.size();
  return r;
}

}  // namespace infobot::runner
