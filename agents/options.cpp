// agents/options.cpp — see options.h.
#include "agents/options.h"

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

void ReadCommon(ObjectReader& r, CommonOptions* c) {
  c->gamma = r.Float("gamma", c->gamma, 0.0, 1.0);
  c->beta = r.Float("beta", c->beta, 0.0, 100.0);
  c->entropy_coef = r.Float("entropy_coef", c->entropy_coef, 0.0, 100.0);
  c->value_coef = r.Float("value_coef", c->value_coef, 0.0, 100.0);
  c->max_grad_norm = r.Float("max_grad_norm", c->max_grad_norm, 1e-6, 1e6);
  c->lr = r.Float("lr", c->lr, 1e-8, 1.0);
  c->episode_window = static_cast<int>(r.Int("episode_window", c->episode_window, 1, 100000));
}

Json CommonJson(const CommonOptions& c) {
  return Json{{"gamma", c.gamma},         {"beta", c.beta}, {"entropy_coef", c.entropy_coef},
              {"value_coef", c.value_coef}, {"max_grad_norm", c.max_grad_norm}, {"lr", c.lr},
              {"episode_window", c.episode_window}};
}

}  // namespace

Json NetworkOptions::ToJson() const {
  return Json{{"body", body},     {"feature_dim", feature_dim}, {"actor_hidden", actor_hidden},
              {"critic_hidden", critic_hidden}, {"bottleneck", bottleneck}, {"z_dim", z_dim}, {"encoder_hidden", encoder_hidden},
              {"prior", prior},   {"init_log_std", init_log_std}, {"critic", critic}};
}

NetworkOptions NetworkOptions::FromJson(const Json& j, const std::string& path) {
  NetworkOptions o;
  ObjectReader r(j, path);
  o.body = r.Choice("body", o.body, {"mlp", "cnn", "gru"});
  o.feature_dim = static_cast<int>(r.Int("feature_dim", o.feature_dim, 1, 4096));
  o.actor_hidden = ReadSizes(r.Optional("actor_hidden"), r.PathOf("actor_hidden"), o.actor_hidden, false);
  o.critic_hidden = ReadSizes(r.Optional("critic_hidden"), r.PathOf("critic_hidden"), o.critic_hidden, false);
  o.bottleneck = r.Choice("bottleneck", o.bottleneck, {"kl", "none"});
  o.z_dim = static_cast<int>(r.Int("z_dim", o.z_dim, 1, 1024));
  o.encoder_hidden = ReadSizes(r.Optional("encoder_hidden"), r.PathOf("encoder_hidden"), o.encoder_hidden, true);
  o.prior = r.Choice("prior", o.prior, {"normal", "learned"});
  o.init_log_std = r.Float("init_log_std", o.init_log_std, -5.0, 2.0);
  o.critic = r.Choice("critic", o.critic, {"local", "central"});
  r.Finish();
  return o;
}

const CommonOptions& AgentConfig::common() const {
  if (algorithm == "ppo") return ppo.common;
  if (algorithm == "reinforce") return reinforce.common;
  return a2c.common;
}

Json AgentConfig::ToJson() const {
  Json j{{"algorithm", algorithm}};
  if (algorithm == "random") return j;
  j["fast"] = fast;
  j["network"] = network.ToJson();
  Json o = CommonJson(common());
  if (algorithm == "a2c") {
    o["n_steps"] = a2c.n_steps;
    o["rms_alpha"] = a2c.rms_alpha;
    o["rms_eps"] = a2c.rms_eps;
  } else if (algorithm == "ppo") {
    o["n_steps"] = ppo.n_steps;
    o["epochs"] = ppo.epochs;
    o["minibatches"] = ppo.minibatches;
    o["clip"] = ppo.clip;
    o["gae_lambda"] = ppo.gae_lambda;
    o["adam_eps"] = ppo.adam_eps;
  } else {
    o["value_baseline"] = reinforce.value_baseline;
  }
  j["options"] = o;
  j["comm"] = Json{{"mode", comm.mode}};
  if (comm.mode == "gate") j["comm"]["tau"] = comm.tau;
  if (comm.signal_coef != 0) j["comm"]["signal_coef"] = comm.signal_coef;
  if (comm.differentiable) j["comm"]["differentiable"] = true;
  if (comm.predict_goal != 0) j["comm"]["predict_goal"] = comm.predict_goal;
  j["bonus"] = Json{{"type", bonus.type}};
  if (bonus.type != "none") j["bonus"]["beta"] = bonus.beta;
  if (bonus.type == "infobot") j["bonus"]["checkpoint"] = bonus.checkpoint;
  return j;
}

AgentConfig AgentConfig::FromJson(const Json& j, const std::string& path) {
  AgentConfig c;
  ObjectReader r(j, path);
  c.algorithm = r.Choice("algorithm", c.algorithm, {"a2c", "ppo", "reinforce", "random"});
  if (c.algorithm == "random") {
    r.Finish();  // a random agent takes no network or options: they would be silently unused
    return c;
  }
  c.fast = r.Bool("fast", c.fast);
  if (const Json* n = r.Optional("network")) c.network = NetworkOptions::FromJson(*n, r.PathOf("network"));
  if (const Json* o = r.Optional("options")) {
    ObjectReader q(*o, r.PathOf("options"));
    if (c.algorithm == "a2c") {
      ReadCommon(q, &c.a2c.common);
      c.a2c.n_steps = static_cast<int>(q.Int("n_steps", c.a2c.n_steps, 1, 100000));
      c.a2c.rms_alpha = q.Float("rms_alpha", c.a2c.rms_alpha, 0.0, 1.0);
      c.a2c.rms_eps = q.Float("rms_eps", c.a2c.rms_eps, 1e-12, 1.0);
    } else if (c.algorithm == "ppo") {
      ReadCommon(q, &c.ppo.common);
      c.ppo.n_steps = static_cast<int>(q.Int("n_steps", c.ppo.n_steps, 1, 1000000));
      c.ppo.epochs = static_cast<int>(q.Int("epochs", c.ppo.epochs, 1, 1000));
      c.ppo.minibatches = static_cast<int>(q.Int("minibatches", c.ppo.minibatches, 1, 100000));
      c.ppo.clip = q.Float("clip", c.ppo.clip, 1e-6, 10.0);
      c.ppo.gae_lambda = q.Float("gae_lambda", c.ppo.gae_lambda, 0.0, 1.0);
      c.ppo.adam_eps = q.Float("adam_eps", c.ppo.adam_eps, 1e-12, 1.0);
    } else {
      ReadCommon(q, &c.reinforce.common);
      c.reinforce.value_baseline = q.Bool("value_baseline", c.reinforce.value_baseline);
    }
    q.Finish();
  }
  if (const Json* b = r.Optional("bonus")) {
    ObjectReader q(*b, r.PathOf("bonus"));
    c.bonus.type = q.Choice("type", c.bonus.type, {"none", "count", "infobot"});
    c.bonus.beta = q.Float("beta", c.bonus.beta, 0.0, 1e6);
    c.bonus.checkpoint = q.String("checkpoint", "");
    if (c.bonus.type == "infobot" && c.bonus.checkpoint.empty())
      throw ConfigError(q.PathOf("checkpoint"), "the infobot bonus needs the training checkpoint whose encoder it freezes "
                                                "(\"checkpoint\": \"runs/.../checkpoints/latest.pt\")");
    if (c.bonus.type != "infobot" && !c.bonus.checkpoint.empty())
      throw ConfigError(q.PathOf("checkpoint"), "only the infobot bonus reads a checkpoint (type is \"" + c.bonus.type + "\")");
    q.Finish();
  }
  if (const Json* m = r.Optional("comm")) {
    ObjectReader q(*m, r.PathOf("comm"));
    c.comm.mode = q.Choice("mode", c.comm.mode, {"on", "off", "gate"});
    c.comm.tau = q.Float("tau", c.comm.tau, 0.0, 1e6);
    c.comm.signal_coef = q.Float("signal_coef", c.comm.signal_coef, 0.0, 100.0);
    c.comm.differentiable = q.Bool("differentiable", c.comm.differentiable);
    c.comm.predict_goal = q.Float("predict_goal", c.comm.predict_goal, 0.0, 100.0);
    if (c.comm.predict_goal != 0 && c.algorithm != "a2c")
      throw ConfigError(q.PathOf("predict_goal"), "goal prediction is implemented for a2c only (algorithm is \"" +
                                                      c.algorithm + "\")");
    if (c.comm.predict_goal != 0 && c.comm.mode == "off")
      throw ConfigError(q.PathOf("predict_goal"), "needs messages to predict from; \"mode\" is \"off\" (use \"on\" or \"gate\")");
    if (c.comm.differentiable && c.algorithm != "a2c")
      throw ConfigError(q.PathOf("differentiable"), "the differentiable channel is implemented for a2c only (algorithm is \"" +
                                                        c.algorithm + "\")");
    if (c.comm.differentiable && c.comm.mode != "on")
      throw ConfigError(q.PathOf("differentiable"), "needs \"mode\": \"on\" (messages delivered), got \"" +
                                                        c.comm.mode + "\"");
    if (c.comm.signal_coef != 0 && c.algorithm != "a2c")
      throw ConfigError(q.PathOf("signal_coef"), "positive signalling is implemented for a2c only (algorithm is \"" +
                                                     c.algorithm + "\")");
    if (c.comm.mode == "gate" && c.algorithm != "a2c")
      throw ConfigError(q.PathOf("mode"), "the listener gate is implemented for \"a2c\" only (algorithm is \"" +
                                              c.algorithm + "\")");
    if (q.Has("tau") && c.comm.mode != "gate")
      throw ConfigError(q.PathOf("tau"), "tau is the gate's threshold; it needs \"mode\": \"gate\"");
    q.Finish();
  }
  if (c.network.critic == "central" && c.algorithm == "ppo")
    throw ConfigError(JoinPath(JoinPath(path, "network"), "critic"),
                      "the central critic is implemented for a2c and reinforce (PPO's minibatches split the agents of an "
                      "instance); use \"local\" or another algorithm");
  r.Finish();
  return c;
}

}  // namespace infobot::agents
