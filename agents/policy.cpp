// agents/policy.cpp — see policy.h.
#include "agents/policy.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace infobot::agents {

namespace {

// An empty Sequential passes its input through (LibTorch's refuses to run empty).
torch::Tensor Run(torch::nn::Sequential& s, const torch::Tensor& x) { return s->size() == 0 ? x : s->forward(x); }

torch::nn::Sequential Mlp(int in, const std::vector<int>& hidden) {
  torch::nn::Sequential s;
  for (int h : hidden) {
    s->push_back(torch::nn::Linear(in, h));
    s->push_back(torch::nn::Tanh());
    in = h;
  }
  return s;
}

// A Linear as a raw layer; its gradient pointers when `grads` (they must then be defined).
kernels::Layer KernelLayer(torch::nn::LinearImpl& lin, bool grads) {
  INFOBOT_CHECK(lin.bias.defined());
  kernels::Layer l;
  l.w = lin.weight.data_ptr<float>();
  l.b = lin.bias.data_ptr<float>();
  if (grads) {
    INFOBOT_CHECK(lin.weight.grad().defined() && lin.bias.grad().defined());
    l.gw = lin.weight.grad().data_ptr<float>();
    l.gb = lin.bias.grad().data_ptr<float>();
  }
  l.out = static_cast<int>(lin.weight.size(0));
  l.in = static_cast<int>(lin.weight.size(1));
  return l;
}

kernels::Stack KernelStack(const torch::nn::Sequential& seq, bool grads) {
  kernels::Stack s;
  for (const auto& m : *seq) {
    if (auto* lin = m.ptr()->as<torch::nn::LinearImpl>()) {
      s.push_back(KernelLayer(*lin, grads));
    } else {
      INFOBOT_CHECK(m.ptr()->as<torch::nn::TanhImpl>() != nullptr && !s.empty() && !s.back().tanh);
      s.back().tanh = true;
    }
  }
  return s;
}

}  // namespace

Json NetworkShape::ToJson() const {
  Json j{{"obs_shape", obs_shape}, {"goal_dim", goal_dim}, {"nvec", nvec}, {"box_dim", box_dim}};
  if (agents > 1) j["agents"] = agents;
  if (vocabulary > 0) j["vocabulary"] = vocabulary;
  return j;
}

PolicyImpl::PolicyImpl(const NetworkShape& shape, const NetworkOptions& options, bool kernels,
                       kernels::Matmul matmul)
    : shape_(shape), options_(options), kernels_(kernels), matmul_(matmul) {
  int obs_flat = 1;
  for (int d : shape_.obs_shape) obs_flat *= d;
  if (options_.body == "mlp") {
    state_dim_ = obs_flat;
  } else if (options_.body == "cnn") {
    if (shape_.obs_shape.size() != 3)
      throw ConfigError("/agent/network/body", "the cnn body needs a [C, H, W] observation; this scenario's is " +
                                                   Json(shape_.obs_shape).dump() + " (use \"mlp\" or \"gru\")");
    int c = shape_.obs_shape[0], hgt = shape_.obs_shape[1], wid = shape_.obs_shape[2];
    torch::nn::Sequential cnn;
    for (size_t l = 0; l < options_.conv.size(); ++l) {
      const ConvOptions& o = options_.conv[l];
      const int ho = (hgt + 2 * o.padding - o.kernel) / o.stride + 1, wo = (wid + 2 * o.padding - o.kernel) / o.stride + 1;
      if (hgt + 2 * o.padding < o.kernel || wid + 2 * o.padding < o.kernel)
        throw ConfigError("/agent/network/conv/" + std::to_string(l),
                          std::string(options_.conv == NetworkOptions().conv ? "(the default convolutions) " : "") +
                              "a " + std::to_string(o.kernel) + "x" + std::to_string(o.kernel) + " kernel does not fit the " +
                              std::to_string(hgt) + "x" + std::to_string(wid) +
                              " input it gets (the observation is " + Json(shape_.obs_shape).dump() +
                              "); use a smaller kernel, more padding or fewer convolutions");
      cnn->push_back(torch::nn::Conv2d(torch::nn::Conv2dOptions(c, o.channels, o.kernel).stride(o.stride).padding(o.padding)));
      cnn->push_back(torch::nn::ReLU());
      c = o.channels;
      hgt = ho;
      wid = wo;
    }
    cnn->push_back(torch::nn::Flatten());
    cnn_ = register_module("cnn", cnn);
    feature_ = register_module("feature", torch::nn::Linear(c * hgt * wid, options_.feature_dim));
    state_dim_ = options_.feature_dim;
  } else {
    INFOBOT_CHECK(options_.body == "gru");
    feature_ = register_module("feature", torch::nn::Linear(obs_flat, options_.feature_dim));
    gru_ = register_module("gru", torch::nn::GRUCell(options_.feature_dim, options_.feature_dim));
    state_dim_ = options_.feature_dim;
  }
  goal_width_ = shape_.goal_dim;
  if (shape_.vocabulary > 0) {
    instruction_ = register_module(
        "instruction", InstructionEncoder(InstructionOptions{shape_.vocabulary, shape_.goal_dim - 1, options_.instruction,
                                                             options_.instruction_embed, options_.instruction_hidden}));
    goal_width_ = options_.instruction_hidden;
  }
  int actor_in = state_dim_ + goal_width_;
  if (has_bottleneck()) {
    BottleneckOptions bo;
    bo.state_dim = state_dim_;
    bo.goal_dim = goal_width_;
    bo.z_dim = options_.z_dim;
    bo.prior = options_.prior;
    bo.hidden = options_.encoder_hidden;
    bottleneck_ = register_module("bottleneck", Bottleneck(bo));
    actor_in = state_dim_ + options_.z_dim;
  }
  actor_ = register_module("actor", Mlp(actor_in, options_.actor_hidden));
  int critic_in = state_dim_ + goal_width_;
  if (central()) {
    const int A = shape_.agents;
    std::vector<int64_t> order;
    for (int i = 0; i < A; ++i) {
      order.push_back(i);
      for (int k = 0; k < A; ++k)
        if (k != i) order.push_back(k);
    }
    critic_order_ = torch::tensor(order, torch::kInt64);
    critic_in *= A;
  }
  critic_ = register_module("critic", Mlp(critic_in, options_.critic_hidden));
  int64_t n_logits = 0;
  for (int64_t n : shape_.nvec) n_logits += n;
  const int actor_out = options_.actor_hidden.empty() ? actor_in : options_.actor_hidden.back();
  if (n_logits > 0) logits_ = register_module("logits", torch::nn::Linear(actor_out, n_logits));
  if (shape_.box_dim > 0) {
    mean_ = register_module("mean", torch::nn::Linear(actor_out, shape_.box_dim));
    log_std_ = register_parameter("log_std", torch::full({shape_.box_dim}, options_.init_log_std));
  }
  value_ = register_module("value",
                           torch::nn::Linear(options_.critic_hidden.empty() ? critic_in : options_.critic_hidden.back(), 1));
  // Small output layers: near-uniform initial policy, near-zero initial values (common practice).
  torch::NoGradGuard no_grad;
  if (logits_) logits_->weight.mul_(0.01);
  if (mean_) mean_->weight.mul_(0.01);
}

torch::Tensor PolicyImpl::CriticInput(const torch::Tensor& hg) const {
  if (!central()) return hg;
  const int64_t A = shape_.agents, n = hg.size(0), w = hg.size(1);
  INFOBOT_CHECK(n % A == 0);
  return hg.view({n / A, A, w}).index_select(1, critic_order_).reshape({n, A * w});
}

torch::Tensor PolicyImpl::Features(const torch::Tensor& obs) {
  if (options_.body == "mlp") return obs.flatten(1);
  if (options_.body == "cnn") return torch::relu(feature_->forward(cnn_->forward(obs)));
  return torch::tanh(feature_->forward(obs.flatten(1)));
}

PolicyOutput PolicyImpl::Heads(const torch::Tensor& h, const torch::Tensor& goal, const torch::Tensor& eps,
                               bool with_value) {
  torch::Tensor actor_in, kl;
  if (has_bottleneck()) {
    const auto b = bottleneck_->forward(h, goal, eps);
    actor_in = b.decoder_input;
    kl = b.kl;
  } else {
    actor_in = goal_width_ > 0 ? torch::cat({h, goal}, -1) : h;
    kl = torch::zeros({h.size(0)}, h.options());
  }
  const auto a = Run(actor_, actor_in);
  torch::Tensor value;
  if (with_value)
    value = value_->forward(Run(critic_, CriticInput(goal_width_ > 0 ? torch::cat({h, goal}, -1) : h))).squeeze(-1);
  torch::Tensor logits = logits_ ? logits_->forward(a) : torch::Tensor();
  torch::Tensor mean = mean_ ? mean_->forward(a) : torch::Tensor();
  torch::Tensor log_std = mean_ ? log_std_.expand_as(mean) : torch::Tensor();
  return PolicyOutput{ActionDistribution(shape_.nvec, logits, mean, log_std), value, kl, torch::Tensor()};
}

PolicyOutput PolicyImpl::forward(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& hidden,
                                 const torch::Tensor& eps, bool with_value) {
  auto h = Features(obs);
  torch::Tensor next;
  if (recurrent()) {
    next = gru_->forward(h, hidden);
    h = next;
  }
  auto out = Heads(h, EncodeGoal(goal), eps, with_value);
  out.hidden = next;
  return out;
}

PolicyOutput PolicyImpl::Sequence(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& h0,
                                  const torch::Tensor& starts, const torch::Tensor& eps) {
  const int64_t T = obs.size(0), N = obs.size(1);
  auto flat_obs = obs.flatten(0, 1);
  auto flat_goal = goal.flatten(0, 1);
  auto flat_eps = eps.defined() ? eps.flatten(0, 1) : torch::Tensor();
  auto h = Features(flat_obs);
  torch::Tensor last;
  if (recurrent()) {
    auto x = h.view({T, N, -1});
    auto state = h0;
    std::vector<torch::Tensor> outs;
    for (int64_t t = 0; t < T; ++t) {
      state = state * (1.0 - starts[t]).unsqueeze(1);
      state = gru_->forward(x[t], state);
      outs.push_back(state);
    }
    h = torch::stack(outs).flatten(0, 1);
    last = state;
  }
  auto out = Heads(h, EncodeGoal(flat_goal), flat_eps);
  out.hidden = last;
  return out;
}

torch::Tensor PolicyImpl::Value(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& hidden) {
  auto h = Features(obs);
  if (recurrent()) h = gru_->forward(h, hidden);
  const auto g = EncodeGoal(goal);
  return value_->forward(Run(critic_, CriticInput(goal_width_ > 0 ? torch::cat({h, g}, -1) : h))).squeeze(-1);
}

PolicyOutput PolicyImpl::Infer(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& hidden,
                               const torch::Tensor& eps, bool with_value) {
  torch::NoGradGuard no_grad;
  if (recurrent() || !kernels_) return forward(obs, goal, hidden, eps, with_value);
  kernels::Net net;
  INFOBOT_CHECK(KernelLayout(&net, /*grads=*/false));
  const auto x = obs.reshape({obs.size(0), -1}).to(torch::kFloat32).contiguous();
  const auto g = EncodeGoal(goal.to(torch::kFloat32)).contiguous();  // the encoder runs in LibTorch
  const auto e = eps.defined() ? eps.to(torch::kFloat32).contiguous() : torch::Tensor();
  const int n = static_cast<int>(x.size(0));
  INFOBOT_CHECK(!central() || n % shape_.agents == 0);  // the central critic reads whole instances
  infer_.Begin(net, 1, n, /*transposed_weights=*/false);  // one pass: each product transposes what it runs
  infer_.Forward(net, 0, x.data_ptr<float>(), net.G > 0 ? g.data_ptr<float>() : nullptr,
                 e.defined() ? e.data_ptr<float>() : nullptr);
  auto rows = [n](const float* p, int width) { return torch::from_blob(const_cast<float*>(p), {n, width}).clone(); };
  torch::Tensor logits, mean, log_std, value;
  if (logits_) logits = rows(infer_.logits(0), net.logits.out);
  if (mean_) {
    mean = rows(infer_.mean(0), net.mean.out);
    log_std = log_std_.detach().expand_as(mean);
  }
  if (with_value) value = rows(infer_.Values(net, nullptr, nullptr), 1).view({n});
  return PolicyOutput{ActionDistribution(shape_.nvec, logits, mean, log_std), value,
                      rows(infer_.kl(0), 1).view({n}), torch::Tensor()};
}

bool PolicyImpl::KernelLayout(kernels::Net* net, bool grads) {
  if (recurrent()) return false;
  kernels::Net n;
  n.D = state_dim_;
  if (cnn_) {
    int c = shape_.obs_shape[0], hgt = shape_.obs_shape[1], wid = shape_.obs_shape[2];
    size_t l = 0;
    for (const auto& m : *cnn_) {
      auto* conv = m.ptr()->as<torch::nn::Conv2dImpl>();
      if (!conv) continue;  // the ReLUs and the Flatten: part of kernels::Conv and its layout
      const ConvOptions& o = options_.conv[l++];
      kernels::Conv k;
      k.L.w = conv->weight.data_ptr<float>();
      k.L.b = conv->bias.data_ptr<float>();
      if (grads) {
        INFOBOT_CHECK(conv->weight.grad().defined() && conv->bias.grad().defined());
        k.L.gw = conv->weight.grad().data_ptr<float>();
        k.L.gb = conv->bias.grad().data_ptr<float>();
      }
      k.L.in = c * o.kernel * o.kernel;
      k.L.out = o.channels;
      k.C = c;
      k.H = hgt;
      k.W = wid;
      k.k = o.kernel;
      k.stride = o.stride;
      k.pad = o.padding;
      c = o.channels;
      hgt = k.Ho();
      wid = k.Wo();
      n.body.convs.push_back(k);
    }
    n.body.feature = KernelLayer(*feature_, grads);
    n.body.feature.relu = true;
  }
  n.G = goal_width_;  // the encoded instruction with an instruction encoder (not in the layout: A2C trains it by autograd)
  if (has_bottleneck()) {
    const BottleneckOptions& bo = bottleneck_->options();
    n.Z = bo.z_dim;
    n.min_logvar = static_cast<float>(bo.min_logvar);
    n.max_logvar = static_cast<float>(bo.max_logvar);
    n.encoder = KernelStack(bottleneck_->encoder(), grads);
    if (bottleneck_->prior_net()) n.prior = KernelStack(bottleneck_->prior_net(), grads);
  }
  n.actor = KernelStack(actor_, grads);
  if (logits_) n.logits = KernelLayer(*logits_, grads);
  if (mean_) {
    n.mean = KernelLayer(*mean_, grads);
    n.log_std = log_std_.data_ptr<float>();
    if (grads) {
      INFOBOT_CHECK(log_std_.grad().defined());
      n.g_log_std = log_std_.grad().data_ptr<float>();
    }
  }
  for (int64_t k : shape_.nvec) n.nvec.push_back(static_cast<int>(k));
  n.critic = KernelStack(critic_, grads);
  n.critic.push_back(KernelLayer(*value_, grads));
  n.agents = shape_.agents;
  n.central = central();
  n.matmul = matmul_;
  *net = std::move(n);
  return true;
}

void PolicyImpl::EnableObsNorm() {
  if (obs_norm_) return;
  std::vector<int64_t> shape(shape_.obs_shape.begin(), shape_.obs_shape.end());
  obs_norm_ = register_module("obs_norm", RunningNorm(shape));
}

torch::Tensor PolicyImpl::InferValue(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& hidden) {
  torch::NoGradGuard no_grad;
  if (recurrent() || !kernels_) return Value(obs, goal, hidden);
  kernels::Net net;
  INFOBOT_CHECK(KernelLayout(&net, /*grads=*/false));
  const auto x = obs.reshape({obs.size(0), -1}).to(torch::kFloat32).contiguous();
  const auto g = EncodeGoal(goal.to(torch::kFloat32)).contiguous();
  const int n = static_cast<int>(x.size(0));
  INFOBOT_CHECK(!central() || n % shape_.agents == 0);  // the central critic reads whole instances
  infer_.Begin(net, 1, n, /*transposed_weights=*/false);  // the critic alone
  infer_.SetRows(net, 0, x.data_ptr<float>(), net.G > 0 ? g.data_ptr<float>() : nullptr);
  return torch::from_blob(const_cast<float*>(infer_.Values(net, nullptr, nullptr)), {n}).clone();
}

}  // namespace infobot::agents
