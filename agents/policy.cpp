// agents/policy.cpp — see policy.h.
#include "agents/policy.h"

#include <algorithm>
#include <cmath>

#include "agents/fast_mlp.h"
#include "core/error.h"

namespace infobot::agents {

namespace {

torch::nn::Sequential Mlp(int in, const std::vector<int>& hidden) {
  torch::nn::Sequential s;
  for (int h : hidden) {
    s->push_back(torch::nn::Linear(in, h));
    s->push_back(torch::nn::Tanh());
    in = h;
  }
  return s;
}

// Runs a stack of Linear and Tanh modules on n rows of x (width `in`, row stride ldx) through the
// ping-pong buffers a and b; returns the output width and sets *y to the output rows.
int RunStack(const torch::nn::Sequential& seq, const float* x, int n, int in, int ldx, std::vector<float>& a,
             std::vector<float>& b, const float** y) {
  const float* cur = x;
  int width = in, ld = ldx;
  bool into_a = true;
  for (const auto& m : *seq) {
    if (auto* lin = m.ptr()->as<torch::nn::LinearImpl>()) {
      const int out = static_cast<int>(lin->weight.size(0));
      std::vector<float>& dst = into_a ? a : b;
      into_a = !into_a;
      dst.resize(static_cast<size_t>(n) * out);
      fast::Linear(cur, n, width, ld, lin->weight.data_ptr<float>(),
                   lin->bias.defined() ? lin->bias.data_ptr<float>() : nullptr, out, dst.data(), out);
      cur = dst.data();
      width = ld = out;
    } else {
      INFOBOT_CHECK(m.ptr()->as<torch::nn::TanhImpl>() != nullptr);
      INFOBOT_CHECK(cur != x);  // a stack starts with a Linear, so tanh never touches the input
      fast::Tanh(const_cast<float*>(cur), n, width, ld);
    }
  }
  *y = cur;
  return ld;
}

// Rows [h, g] (n rows, D + G wide) into out.
void ConcatRows(const float* h, int D, const float* g, int G, int n, std::vector<float>& out) {
  out.resize(static_cast<size_t>(n) * (D + G));
  for (int r = 0; r < n; ++r) {
    float* row = out.data() + static_cast<size_t>(r) * (D + G);
    std::copy(h + static_cast<size_t>(r) * D, h + static_cast<size_t>(r + 1) * D, row);
    std::copy(g + static_cast<size_t>(r) * G, g + static_cast<size_t>(r + 1) * G, row + D);
  }
}

// The critic and value layer on n rows of [h, g] (`width` wide): V [n].
torch::Tensor CriticRows(const torch::nn::Sequential& critic, torch::nn::LinearImpl& value, const float* hg, int n,
                         int width, std::vector<float>& a, std::vector<float>& b) {
  const float* c = nullptr;
  const int cw = RunStack(critic, hg, n, width, width, a, b, &c);
  torch::Tensor v = torch::empty({n});
  fast::Linear(c, n, cw, cw, value.weight.data_ptr<float>(), value.bias.data_ptr<float>(), 1, v.data_ptr<float>(), 1);
  return v;
}

fused::Layer FusedOf(torch::nn::LinearImpl& lin) {
  INFOBOT_CHECK(lin.weight.grad().defined() && lin.bias.defined() && lin.bias.grad().defined());
  fused::Layer l;
  l.w = lin.weight.data_ptr<float>();
  l.b = lin.bias.data_ptr<float>();
  l.gw = lin.weight.grad().data_ptr<float>();
  l.gb = lin.bias.grad().data_ptr<float>();
  l.out = static_cast<int>(lin.weight.size(0));
  l.in = static_cast<int>(lin.weight.size(1));
  return l;
}

fused::Stack FusedStack(const torch::nn::Sequential& seq) {
  fused::Stack s;
  for (const auto& m : *seq) {
    if (auto* lin = m.ptr()->as<torch::nn::LinearImpl>()) {
      s.push_back(FusedOf(*lin));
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
  return j;
}

PolicyImpl::PolicyImpl(const NetworkShape& shape, const NetworkOptions& options, bool kernels)
    : shape_(shape), options_(options), kernels_(kernels) {
  int obs_flat = 1;
  for (int d : shape_.obs_shape) obs_flat *= d;
  if (options_.body == "mlp") {
    state_dim_ = obs_flat;
  } else if (options_.body == "cnn") {
    if (shape_.obs_shape.size() != 3)
      throw ConfigError("/agent/network/body", "the cnn body needs a [C, H, W] observation; this scenario's is " +
                                                   Json(shape_.obs_shape).dump() + " (use \"mlp\" or \"gru\")");
    const int c = shape_.obs_shape[0], hgt = shape_.obs_shape[1], wid = shape_.obs_shape[2];
    // Small grids (MiniGrid views are 7x7): two 2x2 convolutions keep spatial detail.
    cnn_ = register_module("cnn", torch::nn::Sequential(torch::nn::Conv2d(torch::nn::Conv2dOptions(c, 16, 2)),
                                                        torch::nn::ReLU(),
                                                        torch::nn::Conv2d(torch::nn::Conv2dOptions(16, 32, 2)),
                                                        torch::nn::ReLU(), torch::nn::Flatten()));
    const int flat = 32 * std::max(1, hgt - 2) * std::max(1, wid - 2);
    feature_ = register_module("feature", torch::nn::Linear(flat, options_.feature_dim));
    state_dim_ = options_.feature_dim;
  } else {
    INFOBOT_CHECK(options_.body == "gru");
    feature_ = register_module("feature", torch::nn::Linear(obs_flat, options_.feature_dim));
    gru_ = register_module("gru", torch::nn::GRUCell(options_.feature_dim, options_.feature_dim));
    state_dim_ = options_.feature_dim;
  }
  int actor_in = state_dim_ + shape_.goal_dim;
  if (has_bottleneck()) {
    BottleneckOptions bo;
    bo.state_dim = state_dim_;
    bo.goal_dim = shape_.goal_dim;
    bo.z_dim = options_.z_dim;
    bo.prior = options_.prior;
    bo.hidden = options_.encoder_hidden;
    bottleneck_ = register_module("bottleneck", Bottleneck(bo));
    actor_in = state_dim_ + options_.z_dim;
  }
  actor_ = register_module("actor", Mlp(actor_in, options_.actor_hidden));
  int critic_in = state_dim_ + shape_.goal_dim;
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
  if (n_logits > 0) logits_ = register_module("logits", torch::nn::Linear(options_.actor_hidden.back(), n_logits));
  if (shape_.box_dim > 0) {
    mean_ = register_module("mean", torch::nn::Linear(options_.actor_hidden.back(), shape_.box_dim));
    log_std_ = register_parameter("log_std", torch::full({shape_.box_dim}, options_.init_log_std));
  }
  value_ = register_module("value", torch::nn::Linear(options_.critic_hidden.back(), 1));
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

const float* PolicyImpl::CriticRowsIn(const float* hg, int n, int width, int* critic_width) {
  if (!central()) {
    *critic_width = width;
    return hg;
  }
  const int A = shape_.agents;
  INFOBOT_CHECK(n % A == 0);
  const int64_t* order = critic_order_.data_ptr<int64_t>();
  central_.resize(static_cast<size_t>(n) * A * width);
  for (int r = 0; r < n; ++r) {
    const int base = r - r % A, i = r % A;
    float* out = central_.data() + static_cast<size_t>(r) * A * width;
    for (int k = 0; k < A; ++k)
      std::copy(hg + static_cast<size_t>(base + order[i * A + k]) * width,
                hg + static_cast<size_t>(base + order[i * A + k] + 1) * width, out + static_cast<size_t>(k) * width);
  }
  *critic_width = A * width;
  return central_.data();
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
    actor_in = shape_.goal_dim > 0 ? torch::cat({h, goal}, -1) : h;
    kl = torch::zeros({h.size(0)}, h.options());
  }
  const auto a = actor_->forward(actor_in);
  torch::Tensor value;
  if (with_value)
    value = value_->forward(critic_->forward(CriticInput(shape_.goal_dim > 0 ? torch::cat({h, goal}, -1) : h))).squeeze(-1);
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
  auto out = Heads(h, goal, eps, with_value);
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
  auto out = Heads(h, flat_goal, flat_eps);
  out.hidden = last;
  return out;
}

torch::Tensor PolicyImpl::Value(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& hidden) {
  auto h = Features(obs);
  if (recurrent()) h = gru_->forward(h, hidden);
  return value_->forward(critic_->forward(CriticInput(shape_.goal_dim > 0 ? torch::cat({h, goal}, -1) : h))).squeeze(-1);
}

PolicyOutput PolicyImpl::Infer(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& hidden,
                               const torch::Tensor& eps, bool with_value) {
  torch::NoGradGuard no_grad;
  if (options_.body != "mlp" || !kernels_) return forward(obs, goal, hidden, eps, with_value);
  const auto x = obs.reshape({obs.size(0), -1}).to(torch::kFloat32).contiguous();
  const int n = static_cast<int>(x.size(0)), D = state_dim_, G = shape_.goal_dim;
  const float* h = x.data_ptr<float>();
  torch::Tensor gc;
  if (G > 0) {
    gc = goal.to(torch::kFloat32).contiguous();
    ConcatRows(h, D, gc.data_ptr<float>(), G, n, hg_);
  }
  const float* hg = G > 0 ? hg_.data() : h;  // [h, g] rows, D + G wide
  torch::Tensor kl = torch::zeros({n});
  const float* actor_x = hg;
  int actor_in = D + G;
  if (has_bottleneck()) {
    const BottleneckOptions& bo = bottleneck_->options();
    const int Z = bo.z_dim;
    const float lo = static_cast<float>(bo.min_logvar), hi = static_cast<float>(bo.max_logvar);
    const float* st = nullptr;  // encoder output rows [mu, logvar]
    const int sw = RunStack(bottleneck_->encoder(), hg, n, D + G, D + G, a_, b_, &st);
    INFOBOT_CHECK(sw == 2 * Z);
    const float* qs = nullptr;  // learned prior rows [mu_q, logvar_q]
    if (bottleneck_->prior_net()) RunStack(bottleneck_->prior_net(), h, n, D, D, c_, d_, &qs);
    torch::Tensor ec;
    const float* e = nullptr;
    if (eps.defined()) {
      ec = eps.to(torch::kFloat32).contiguous();
      e = ec.data_ptr<float>();
    }
    hz_.resize(static_cast<size_t>(n) * (D + Z));
    float* klp = kl.data_ptr<float>();
    for (int r = 0; r < n; ++r) {
      float* row = hz_.data() + static_cast<size_t>(r) * (D + Z);
      std::copy(h + static_cast<size_t>(r) * D, h + static_cast<size_t>(r + 1) * D, row);
      float sum = 0.f;
      for (int k = 0; k < Z; ++k) {
        const float mu = st[r * sw + k], lv = std::clamp(st[r * sw + Z + k], lo, hi);
        row[D + k] = e ? mu + std::exp(0.5f * lv) * e[r * Z + k] : mu;
        sum += qs ? fast::GaussianKlTerm(mu, lv, qs[r * sw + k], std::clamp(qs[r * sw + Z + k], lo, hi))
                  : fast::StandardKlTerm(mu, lv);
      }
      klp[r] = sum;
    }
    actor_x = hz_.data();
    actor_in = D + Z;
  }
  const float* a = nullptr;
  const int aw = RunStack(actor_, actor_x, n, actor_in, actor_in, a_, b_, &a);
  torch::Tensor logits, mean, log_std, value;
  if (logits_) {
    const int L = static_cast<int>(logits_->weight.size(0));
    logits = torch::empty({n, L});
    fast::Linear(a, n, aw, aw, logits_->weight.data_ptr<float>(), logits_->bias.data_ptr<float>(), L,
                 logits.data_ptr<float>(), L);
  }
  if (mean_) {
    const int B = shape_.box_dim;
    mean = torch::empty({n, B});
    fast::Linear(a, n, aw, aw, mean_->weight.data_ptr<float>(), mean_->bias.data_ptr<float>(), B,
                 mean.data_ptr<float>(), B);
    log_std = log_std_.detach().expand_as(mean);
  }
  if (with_value) {  // the [h, g] rows built above
    int cw = 0;
    const float* cin = CriticRowsIn(hg, n, D + G, &cw);
    value = CriticRows(critic_, *value_, cin, n, cw, c_, d_);
  }
  return PolicyOutput{ActionDistribution(shape_.nvec, logits, mean, log_std), value, kl, torch::Tensor()};
}

bool PolicyImpl::FusedLayout(fused::Net* net) {
  if (options_.body != "mlp") return false;
  fused::Net n;
  n.D = state_dim_;
  n.G = shape_.goal_dim;
  if (has_bottleneck()) {
    const BottleneckOptions& bo = bottleneck_->options();
    n.Z = bo.z_dim;
    n.min_logvar = static_cast<float>(bo.min_logvar);
    n.max_logvar = static_cast<float>(bo.max_logvar);
    n.encoder = FusedStack(bottleneck_->encoder());
    if (bottleneck_->prior_net()) n.prior = FusedStack(bottleneck_->prior_net());
  }
  n.actor = FusedStack(actor_);
  if (logits_) n.logits = FusedOf(*logits_);
  if (mean_) {
    n.mean = FusedOf(*mean_);
    INFOBOT_CHECK(log_std_.grad().defined());
    n.log_std = log_std_.data_ptr<float>();
    n.g_log_std = log_std_.grad().data_ptr<float>();
  }
  for (int64_t k : shape_.nvec) n.nvec.push_back(static_cast<int>(k));
  n.critic = FusedStack(critic_);
  n.critic.push_back(FusedOf(*value_));
  n.agents = shape_.agents;
  n.central = central();
  *net = std::move(n);
  return true;
}

torch::Tensor PolicyImpl::InferValue(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& hidden) {
  torch::NoGradGuard no_grad;
  if (options_.body != "mlp" || !kernels_) return Value(obs, goal, hidden);
  const auto x = obs.reshape({obs.size(0), -1}).to(torch::kFloat32).contiguous();
  const int n = static_cast<int>(x.size(0)), D = state_dim_, G = shape_.goal_dim;
  const float* h = x.data_ptr<float>();
  torch::Tensor gc;
  std::vector<float>& hg = hz_;  // free here (Infer has finished with it)
  if (G > 0) {
    gc = goal.to(torch::kFloat32).contiguous();
    ConcatRows(h, D, gc.data_ptr<float>(), G, n, hg);
  }
  int cw = 0;
  const float* cin = CriticRowsIn(G > 0 ? hg.data() : h, n, D + G, &cw);
  return CriticRows(critic_, *value_, cin, n, cw, c_, d_);
}

}  // namespace infobot::agents
