// agents/options.cpp — see options.h.
#include "agents/options.h"

#include <algorithm>

#include "agents/algorithm.h"
#include "agents/explore/bonus_specs.h"
#include "agents/kernels/gemm.h"

#include "core/error.h"

namespace infobot::agents {

namespace {

std::vector<int> ReadSizes(const Json* v, const std::string& path, std::vector<int> fallback, bool allow_empty) {
  if (!v) return fallback;
  if (!v->is_array() || (v->empty() && !allow_empty))
    throw ConfigError(path, std::string("expected a ") + (allow_empty ? "" : "non-empty ") + "list of layer sizes" +
                                (allow_empty ? " ([] for linear)" : "") + ", got " + DescribeValue(*v));
  std::vector<int> out;
  for (size_t i = 0; i < v->size(); ++i) out.push_back(static_cast<int>(ReadInt((*v)[i], JoinPath(path, i), 1, 4096)));
  return out;
}

// agent.network.conv: a non-empty list of {"channels", "kernel", "stride", "padding"} objects.
std::vector<ConvOptions> ReadConvs(const Json* v, const std::string& path, std::vector<ConvOptions> fallback) {
  if (!v) return fallback;
  if (!v->is_array() || v->empty())
    throw ConfigError(path, "expected a non-empty list of convolutions such as [{\"channels\": 16, \"kernel\": 3}], got " +
                                DescribeValue(*v));
  std::vector<ConvOptions> out;
  for (size_t i = 0; i < v->size(); ++i) {
    ObjectReader r((*v)[i], JoinPath(path, i));
    ConvOptions c;
    c.channels = static_cast<int>(r.Int("channels", c.channels, 1, 1024));
    c.kernel = static_cast<int>(r.Int("kernel", c.kernel, 1, 16));
    c.stride = static_cast<int>(r.Int("stride", c.stride, 1, 16));
    c.padding = static_cast<int>(r.Int("padding", c.padding, 0, 16));
    r.Finish();
    out.push_back(c);
  }
  return out;
}

// The registered algorithms that have a capability, for messages: "a2c", "a2c and reinforce".
std::string Capable(bool AlgorithmSpec::*flag, bool quoted) {
  std::vector<std::string> names;
  for (const auto& n : AlgorithmRegistry::Get().Names())
    if (AlgorithmRegistry::Get().Find(n)->*flag) names.push_back(quoted ? "\"" + n + "\"" : n);
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) out += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  return out;
}

// agent.bonus: "type" picks the table (explore/bonus_specs.cpp), which reads every other key.
BonusOptions ReadBonus(const Json& b, const std::string& path, const AgentConfig& c, const AlgorithmSpec& spec) {
  if (!b.is_object()) throw ConfigError(path, "expected an object such as {\"type\": \"count\", \"beta\": 0.01}, got " + DescribeValue(b));
  BonusOptions out;
  {
    ObjectReader q(b, path);
    out.type = q.Choice("type", out.type, BonusTypes());
  }
  const std::string type_path = JoinPath(path, "type");
  Json rest = b;
  rest.erase("type");
  if (!out.enabled()) {
    if (!rest.empty())
      throw ConfigError(JoinPath(path, rest.begin().key()),
                        "bonus type \"none\" takes no parameters (set \"type\" to one of " + JoinQuoted(BonusTypes()) + ")");
    return out;
  }
  out.params = FindBonusSpec(out.type)->params.Resolve(rest, path);
  if (!spec.bonus)
    throw ConfigError(type_path, "exploration bonuses are not implemented for " + c.algorithm + " (use \"none\", or a2c, ppo or reinforce)");
  if (c.algorithm == "ppo" && c.options.Bool("normalize_obs"))
    throw ConfigError(type_path, "the bonus reads the raw observations and ppo's normalize_obs feeds the normalised ones: turn one of them off");
  if (out.type == "infobot" && out.params.Str("checkpoint").empty())
    throw ConfigError(JoinPath(path, "checkpoint"), "the infobot bonus needs the training checkpoint whose encoder it freezes "
                                                    "(\"checkpoint\": \"runs/.../checkpoints/latest.pt\")");
  return out;
}

}  // namespace

Json NetworkOptions::ToJson() const {
  Json j{{"body", body},     {"feature_dim", feature_dim}, {"actor_hidden", actor_hidden},
         {"critic_hidden", critic_hidden}, {"bottleneck", bottleneck}, {"z_dim", z_dim}, {"encoder_hidden", encoder_hidden},
         {"prior", prior},   {"init_log_std", init_log_std}, {"critic", critic}};
  if (body == "cnn") {  // only where it is used, so that other configs read as before
    Json c = Json::array();
    for (const ConvOptions& l : conv)
      c.push_back(Json{{"channels", l.channels}, {"kernel", l.kernel}, {"stride", l.stride}, {"padding", l.padding}});
    j["conv"] = c;
  }
  const NetworkOptions d;  // the encoder's keys only where they differ, so that other configs read as before
  if (instruction != d.instruction) j["instruction"] = instruction;
  if (instruction_embed != d.instruction_embed) j["instruction_embed"] = instruction_embed;
  if (instruction_hidden != d.instruction_hidden) j["instruction_hidden"] = instruction_hidden;
  return j;
}

NetworkOptions NetworkOptions::FromJson(const Json& j, const std::string& path) {
  return FromJson(j, path, NetworkOptions());
}

NetworkOptions NetworkOptions::FromJson(const Json& j, const std::string& path, const NetworkOptions& defaults) {
  NetworkOptions o = defaults;
  ObjectReader r(j, path);
  o.body = r.Choice("body", o.body, {"mlp", "cnn", "gru"});
  o.feature_dim = static_cast<int>(r.Int("feature_dim", o.feature_dim, 1, 4096));
  o.actor_hidden = ReadSizes(r.Optional("actor_hidden"), r.PathOf("actor_hidden"), o.actor_hidden, true);
  o.critic_hidden = ReadSizes(r.Optional("critic_hidden"), r.PathOf("critic_hidden"), o.critic_hidden, true);
  o.conv = ReadConvs(r.Optional("conv"), r.PathOf("conv"), o.conv);
  if (r.Optional("conv") && o.body != "cnn")
    throw ConfigError(r.PathOf("conv"), "the convolutions are the cnn body's; this network's body is \"" + o.body +
                                            "\" (set \"body\": \"cnn\" or drop \"conv\")");
  o.bottleneck = r.Choice("bottleneck", o.bottleneck, {"kl", "none"});
  o.z_dim = static_cast<int>(r.Int("z_dim", o.z_dim, 1, 1024));
  o.encoder_hidden = ReadSizes(r.Optional("encoder_hidden"), r.PathOf("encoder_hidden"), o.encoder_hidden, true);
  o.prior = r.Choice("prior", o.prior, {"normal", "learned"});
  o.init_log_std = r.Float("init_log_std", o.init_log_std, -5.0, 2.0);
  o.critic = r.Choice("critic", o.critic, {"local", "central"});
  o.instruction = r.Choice("instruction", o.instruction, {"lstm", "bow"});
  o.instruction_embed = static_cast<int>(r.Int("instruction_embed", o.instruction_embed, 1, 1024));
  o.instruction_hidden = static_cast<int>(r.Int("instruction_hidden", o.instruction_hidden, 1, 1024));
  r.Finish();
  return o;
}

Json AgentConfig::ToJson() const {
  Json j{{"algorithm", algorithm}};
  if (!AlgorithmRegistry::Get().Find(algorithm)->learns) return j;
  j["fast"] = fast;
  j["matmul"] = matmul;
  j["network"] = network.ToJson();
  j["options"] = options.ToJson();
  j["comm"] = Json{{"mode", comm.mode}};
  if (comm.mode == "gate") j["comm"]["tau"] = comm.tau;
  if (comm.gate_warmup != 0) j["comm"]["gate_warmup"] = comm.gate_warmup;
  if (comm.tau_warmup != 0) j["comm"]["tau_warmup"] = comm.tau_warmup;
  if (comm.kl_cost != "latent") j["comm"]["kl_cost"] = comm.kl_cost;
  if (comm.habit != "withheld") j["comm"]["habit"] = comm.habit;
  if (comm.signal_coef != 0) j["comm"]["signal_coef"] = comm.signal_coef;
  if (comm.differentiable) j["comm"]["differentiable"] = true;
  if (comm.predict_goal != 0) j["comm"]["predict_goal"] = comm.predict_goal;
  if (goal.enabled()) j["goal"] = Json{{"type", goal.type}, {"buffer", goal.buffer}, {"refresh", goal.refresh}};
  j["bonus"] = Json{{"type", bonus.type}};
  if (bonus.enabled()) j["bonus"].update(bonus.params.ToJson());
  return j;
}

AgentConfig AgentConfig::FromJson(const Json& j, const std::string& path) {
  AgentConfig c;
  ObjectReader r(j, path);
  c.algorithm = r.Choice("algorithm", c.algorithm, AlgorithmRegistry::Get().Names());
  const AlgorithmSpec& spec = *AlgorithmRegistry::Get().Find(c.algorithm);
  if (!spec.learns) {
    r.Finish();  // an agent without a network takes no network or options: they would be silently unused
    c.options = spec.options.Resolve(Json(), r.PathOf("options"));
    return c;
  }
  c.fast = r.Bool("fast", c.fast);
  c.matmul = r.Choice("matmul", c.matmul, {kernels::kMatmulNames.begin(), kernels::kMatmulNames.end()});
  c.network = spec.network;
  if (const Json* n = r.Optional("network")) c.network = NetworkOptions::FromJson(*n, r.PathOf("network"), spec.network);
  if (std::find(spec.bodies.begin(), spec.bodies.end(), c.network.body) == spec.bodies.end())
    throw ConfigError(JoinPath(r.PathOf("network"), "body"), "\"" + c.network.body + "\" is not implemented for " +
                                                                 c.algorithm + " (it has " + JoinQuoted(spec.bodies, " and ") + ")");
  if (!spec.empty_actor && c.network.actor_hidden.empty())
    throw ConfigError(JoinPath(r.PathOf("network"), "actor_hidden"),
                      c.algorithm + "'s actor needs at least one hidden layer (e.g. [256, 256]); [] is for the on-policy "
                                    "learners, whose heads can read their input directly");
  const Json* o = r.Optional("options");
  c.options = spec.options.Resolve(o ? *o : Json(), r.PathOf("options"));
  if (const Json* b = r.Optional("bonus")) c.bonus = ReadBonus(*b, r.PathOf("bonus"), c, spec);
  if (const Json* g = r.Optional("goal")) {
    ObjectReader q(*g, r.PathOf("goal"));
    c.goal.type = q.Choice("type", c.goal.type, {"none", "high_value", "low_value"});
    c.goal.buffer = q.Int("buffer", c.goal.buffer, 1, 10000000);
    c.goal.refresh = q.Int("refresh", c.goal.refresh, 1, int64_t{1} << 40);
    q.Finish();
  }
  if (const Json* m = r.Optional("comm")) {
    ObjectReader q(*m, r.PathOf("comm"));
    c.comm.mode = q.Choice("mode", c.comm.mode, {"on", "off", "gate"});
    c.comm.tau = q.Float("tau", c.comm.tau, 0.0, 1e6);
    c.comm.signal_coef = q.Float("signal_coef", c.comm.signal_coef, 0.0, 100.0);
    c.comm.differentiable = q.Bool("differentiable", c.comm.differentiable);
    c.comm.predict_goal = q.Float("predict_goal", c.comm.predict_goal, 0.0, 100.0);
    c.comm.gate_warmup = q.Float("gate_warmup", c.comm.gate_warmup, 0.0, 1.0);
    c.comm.tau_warmup = q.Float("tau_warmup", c.comm.tau_warmup, 0.0, 1.0);
    c.comm.kl_cost = q.Choice("kl_cost", c.comm.kl_cost, {"latent", "action"});
    c.comm.habit = q.Choice("habit", c.comm.habit, {"withheld", "learned"});
    const std::string aids = Capable(&AlgorithmSpec::comm_aids, false);
    if (c.comm.predict_goal != 0 && !spec.comm_aids)
      throw ConfigError(q.PathOf("predict_goal"), "goal prediction is implemented for " + aids + " only (algorithm is \"" +
                                                      c.algorithm + "\")");
    if (c.comm.predict_goal != 0 && c.comm.mode == "off")
      throw ConfigError(q.PathOf("predict_goal"), "needs messages to predict from; \"mode\" is \"off\" (use \"on\" or \"gate\")");
    if (c.comm.differentiable && !spec.comm_aids)
      throw ConfigError(q.PathOf("differentiable"), "the differentiable channel is implemented for " + aids +
                                                        " only (algorithm is \"" + c.algorithm + "\")");
    if (c.comm.differentiable && c.comm.mode != "on")
      throw ConfigError(q.PathOf("differentiable"), "needs \"mode\": \"on\" (messages delivered), got \"" +
                                                        c.comm.mode + "\"");
    if (c.comm.signal_coef != 0 && !spec.comm_aids)
      throw ConfigError(q.PathOf("signal_coef"), "positive signalling is implemented for " + aids +
                                                     " only (algorithm is \"" + c.algorithm + "\")");
    if (c.comm.mode == "gate" && !spec.comm_aids)
      throw ConfigError(q.PathOf("mode"), "the listener gate is implemented for " + Capable(&AlgorithmSpec::comm_aids, true) +
                                              " only (algorithm is \"" + c.algorithm + "\")");
    if (q.Has("tau") && c.comm.mode != "gate")
      throw ConfigError(q.PathOf("tau"), "tau is the gate's threshold; it needs \"mode\": \"gate\"");
    if (c.comm.kl_cost == "action" && !spec.comm_aids)
      throw ConfigError(q.PathOf("kl_cost"), "the action-level KL cost is implemented for " + aids +
                                                 " only (algorithm is \"" + c.algorithm + "\")");
    if (c.comm.kl_cost == "action" && c.comm.mode == "off")
      throw ConfigError(q.PathOf("kl_cost"), "\"action\" prices the messages a listener hears; \"mode\" is \"off\" "
                                             "(use \"on\" or \"gate\")");
    if (c.comm.habit == "learned" && !spec.comm_aids)
      throw ConfigError(q.PathOf("habit"), "the learned habit is implemented for " + aids + " only (algorithm is \"" +
                                               c.algorithm + "\")");
    if (c.comm.habit == "learned" && c.comm.mode == "off")
      throw ConfigError(q.PathOf("habit"), "a habit is what a listener does without its messages; \"mode\" is \"off\" "
                                           "(use \"on\" or \"gate\")");
    for (const char* key : {"gate_warmup", "tau_warmup"})
      if (q.Has(key) && c.comm.mode != "gate")
        throw ConfigError(q.PathOf(key), std::string(key) + " schedules the gate; it needs \"mode\": \"gate\"");
    q.Finish();
  }
  if (c.network.critic == "central" && !spec.central_critic)
    throw ConfigError(JoinPath(JoinPath(path, "network"), "critic"),
                      "the central critic is implemented for " + Capable(&AlgorithmSpec::central_critic, false) +
                          " (algorithm is \"" + c.algorithm + "\"); use \"local\" or another algorithm");
  r.Finish();
  return c;
}

}  // namespace infobot::agents
