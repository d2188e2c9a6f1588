// runner/checkpoint_play.cpp — see checkpoint_play.h.
#include "runner/checkpoint_play.h"

#include <filesystem>

#include "agents/env_tensors.h"
#include "agents/threads.h"
#include "comm/gate.h"
#include "core/error.h"
#include "runner/run_agent.h"

namespace infobot::runner {

namespace fs = std::filesystem;

LoadedCheckpoint LoadForEvaluation(const std::string& checkpoint, const std::string& scenario_target,
                                   const std::vector<std::string>& params, int episodes, std::optional<bool> greedy) {
  agents::PinThreads();
  if (!fs::exists(checkpoint)) throw RuntimeError("no checkpoint at " + checkpoint);
  // Absolute first: `eval latest.pt` from inside checkpoints/ has no parent in its own path.
  const fs::path run_dir = fs::absolute(checkpoint).lexically_normal().parent_path().parent_path();
  const std::string config = (run_dir / "config.json").string();
  if (!fs::exists(config))
    throw RuntimeError("no " + config + " next to the checkpoint (expected <run>/checkpoints/<file>.pt)");
  LoadedCheckpoint l;
  l.e = LoadExperimentFile(config);
  const Experiment& e = l.e;
  l.seed = e.seeds[0];
  l.env = std::make_unique<scenarios::VectorEnv>(e.scenario, e.num_envs, l.seed);
  l.agent = MakeRunAgent(e, l.seed, *l.env);
  l.agent->LoadCheckpoint(checkpoint);
  if (scenario_target.empty()) {
    Json spec = {{"name", e.scenario->info().name}, {"params", e.scenario->params().ToJson()}};
    for (const std::string& kv : params) {
      const size_t eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) throw ConfigError("--param", "expected name=value, got '" + kv + "'");
      Json v = Json::parse(kv.substr(eq + 1), nullptr, false);
      if (v.is_discarded()) v = kv.substr(eq + 1);
      spec["params"][kv.substr(0, eq)] = v;
    }
    l.scenario = scenarios::MakeScenario(spec, "/scenario");
  } else {
    l.scenario = ScenarioFromTarget(scenario_target, params);
  }
  l.options = EvalOptionsFor(e, l.scenario, SeedFor(l.seed, 9000));
  l.options.episodes = episodes;
  l.greedy_from_run = !greedy.has_value();
  l.options.greedy = greedy.value_or(e.eval_greedy);
  return l;
}

// The trained policy of a loaded checkpoint; `what` names the command for the refusal.
const agents::Trainer& Learner(const LoadedCheckpoint& l, const std::string& what) {
  const auto* t = dynamic_cast<const agents::Trainer*>(l.agent.get());
  if (!t)
    throw ConfigError("CHECKPOINT", "infobot " + what + " is not implemented for " + l.e.agent.algorithm +
                                        " checkpoints (evaluate it with infobot eval)");
  return *t;
}

void CheckPlayable(const LoadedCheckpoint& l, const std::string& what) {
  scenarios::VectorEnv probe(l.scenario, 1, 0);
  agents::EnvTensors io(probe);
  const agents::Trainer& t = Learner(l, what);
  const auto want = t.goal_provider() ? agents::StateGoalShape(io.shape()) : io.shape();
  if (want.ToJson() != t.policy()->shape().ToJson())
    throw RuntimeError("cannot play this checkpoint on " + l.scenario->info().name + ": its spaces " +
                       want.ToJson().dump() + " differ from the policy's " + t.policy()->shape().ToJson().dump());
}

PolicyActor::PolicyActor(const LoadedCheckpoint& l, std::string name)
    : policy_(Learner(l, "render").policy()), info_(l.scenario->info()), greedy_(l.options.greedy),
      filter_(l.options.filter), name_(std::move(name)),
      gen_(at::detail::createCPUGenerator(SeedFor(l.options.seed, 78))) {
  const auto& provider = Learner(l, "render").goal_provider();
  if (provider) fixed_goal_ = provider->goal().unsqueeze(0).expand({info_.num_agents(), -1});
  const auto& a = info_.agents[0];
  shape_.push_back(info_.num_agents());
  for (int d : a.observation.shape()) shape_.push_back(d);
  if (l.options.withhold_messages) delivery_.assign(static_cast<size_t>(info_.num_agents()) * info_.num_agents(), 0);
  if (filter_) {  // the gate as the run has it at the checkpoint: its schedule, its habit
    filter_->SetStep(l.agent->env_steps());
    Learner(l, "render").ConnectFilter(*filter_);
  }
}

void PolicyActor::EpisodeStart() {
  if (policy_->recurrent()) hidden_ = torch::zeros({info_.num_agents(), policy_->hidden_size()});
}

void PolicyActor::Act(const float* obs, const float* goal, int32_t* discrete, float* continuous) {
  torch::NoGradGuard no_grad;
  const int A = info_.num_agents(), G = info_.agents[0].goal.size();
  const auto o = policy_->Normalise(torch::from_blob(const_cast<float*>(obs), shape_).clone());
  auto g = fixed_goal_.defined() ? fixed_goal_ : torch::from_blob(const_cast<float*>(goal), {A, G}).clone();
  const auto heard = g;
  if (filter_) g = filter_->Apply(*policy_, o, g, hidden_);
  torch::Tensor eps;
  if (!greedy_ && policy_->has_bottleneck()) eps = at::normal(0.0, 1.0, {A, policy_->z_dim()}, gen_);
  auto out = policy_->Infer(o, g, hidden_, eps, /*with_value=*/false);
  if (policy_->recurrent()) hidden_ = out.hidden;
  torch::Tensor d, c;
  if (greedy_)
    out.dist.Mode(&d, &c);
  else
    out.dist.Sample(gen_, &d, &c);
  for (int a = 0; a < A; ++a) {
    const int nd = info_.agents[a].discrete_actions.size(), nc = info_.agents[a].continuous_actions.size();
    for (int k = 0; k < nd; ++k) discrete[info_.discrete_offset(a) + k] = static_cast<int32_t>(d[a][k].item<int64_t>());
    for (int k = 0; k < nc; ++k) continuous[info_.continuous_offset(a) + k] = c[a][k].item<float>();
  }
  Observe(out, heard, g);
}

void PolicyActor::Observe(const agents::PolicyOutput& out, const torch::Tensor& heard, const torch::Tensor& delivered) {
  const int A = info_.num_agents();
  insight_ = StepInsight();
  for (int a = 0; a < A; ++a) {
    AgentInsight ai;
    for (const auto& lp : out.dist.log_probs()) {
      const auto p = lp[a].exp().to(torch::kFloat32).contiguous();
      ai.probs.emplace_back(p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
    }
    if (out.dist.mean().defined() && out.dist.mean().numel() > 0) {
      const auto m = out.dist.mean()[a].to(torch::kFloat32).contiguous();
      const auto s = out.dist.log_std().expand_as(out.dist.mean())[a].exp().to(torch::kFloat32).contiguous();
      ai.mean.assign(m.data_ptr<float>(), m.data_ptr<float>() + m.numel());
      ai.std.assign(s.data_ptr<float>(), s.data_ptr<float>() + s.numel());
    }
    ai.kl = out.kl.defined() && out.kl.numel() == A ? out.kl[a].item<float>() : 0.f;
    insight_.agents.push_back(std::move(ai));
  }
  const auto* gate = dynamic_cast<const comm::MessageGate*>(filter_.get());
  const int K = info_.agents[0].message_blocks;
  // Blocks are the other agents' in agent order (skipping the listener): A - 1 of them.
  if (!gate || K != A - 1 || !gate->last_kl().defined() || fixed_goal_.defined()) return;
  insight_.gated = gate->filters() && !gate->Open();
  insight_.tau = gate->CurrentTau();
  const int64_t V = heard.size(1) / K;
  const auto h = heard.view({A, K, V}), kept = delivered.view({A, K, V});
  for (int i = 0; i < A; ++i) {
    for (int k = 0; k < K; ++k) {
      if (h[i][k].abs().sum().item<float>() == 0) continue;  // silent or withheld by the environment
      MessageMark m;
      m.listener = i;
      m.speaker = k < i ? k : k + 1;  // blocks in agent order, skipping the listener
      m.symbol = static_cast<int>(h[i][k].argmax().item<int64_t>());
      m.kl = gate->last_kl()[i][k].item<float>();
      m.delivered = kept[i][k].abs().sum().item<float>() > 0;
      insight_.messages.push_back(m);
    }
  }
}

}  // namespace infobot::runner
