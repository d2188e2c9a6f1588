// agents/explore/vime.cpp — see vime.h.
#include "agents/explore/vime.h"

#include <algorithm>
#include <cmath>

#include "agents/checkpoint.h"
#include "core/error.h"

namespace infobot::agents {

namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

torch::Tensor Sigma(const torch::Tensor& rho) { return torch::nn::functional::softplus(rho); }

// KL(N(mu, sigma^2) || N(0, prior^2)) summed over the entries.
torch::Tensor KlToPrior(const torch::Tensor& mu, const torch::Tensor& rho, double prior) {
  const auto s = Sigma(rho);
  return (std::log(prior) - torch::log(s) + (s.pow(2) + mu.pow(2)) / (2 * prior * prior) - 0.5).sum();
}

}  // namespace

VimeBonus::VimeBonus(int64_t obs_dim, std::vector<int64_t> nvec, int box_dim, const VimeOptions& options)
    : options_(options), nvec_(std::move(nvec)), box_dim_(box_dim),
      gen_(at::make_generator<at::CPUGeneratorImpl>(options.seed)), nets_(std::make_shared<Nets>()) {
  const int64_t I = obs_dim + ActionFeatureSize(nvec_, box_dim_), H = options.hidden, O = obs_dim;
  const double rho0 = std::log(std::expm1(options.prior_sd));  // sigma = prior_sd at the start, as VIME
  auto uniform = [&](std::vector<int64_t> sizes, int64_t fan_in) {
    const double b = 1.0 / std::sqrt(static_cast<double>(fan_in));
    return at::rand(sizes, gen_) * (2 * b) - b;
  };
  Nets& n = *nets_;
  n.mu_w1 = n.register_parameter("mu_w1", uniform({H, I}, I));
  n.rho_w1 = n.register_parameter("rho_w1", torch::full({H, I}, rho0));
  n.mu_b1 = n.register_parameter("mu_b1", uniform({H}, I));
  n.rho_b1 = n.register_parameter("rho_b1", torch::full({H}, rho0));
  n.mu_w2 = n.register_parameter("mu_w2", uniform({O, H}, H));
  n.rho_w2 = n.register_parameter("rho_w2", torch::full({O, H}, rho0));
  n.mu_b2 = n.register_parameter("mu_b2", uniform({O}, H));
  n.rho_b2 = n.register_parameter("rho_b2", torch::full({O}, rho0));
  optimizer_ = std::make_unique<torch::optim::Adam>(nets_->parameters(), torch::optim::AdamOptions(options.lr));
  pool_in_ = torch::zeros({options.pool, I});
  pool_out_ = torch::zeros({options.pool, O});
}

VimeBonus::Noise VimeBonus::DrawNoise() {
  const Nets& n = *nets_;
  return {at::normal(0.0, 1.0, n.mu_w1.sizes(), gen_), at::normal(0.0, 1.0, n.mu_b1.sizes(), gen_),
          at::normal(0.0, 1.0, n.mu_w2.sizes(), gen_), at::normal(0.0, 1.0, n.mu_b2.sizes(), gen_)};
}

torch::Tensor VimeBonus::Inputs(const Transition& step) const {
  return torch::cat({step.obs.flatten(1).to(torch::kFloat32), ActionFeatures(step, nvec_)}, 1);
}

torch::Tensor VimeBonus::Nll(const torch::Tensor& x, const torch::Tensor& target, const Noise& e) {
  const Nets& n = *nets_;
  const auto w1 = n.mu_w1 + Sigma(n.rho_w1) * e.w1, b1 = n.mu_b1 + Sigma(n.rho_b1) * e.b1;
  const auto w2 = n.mu_w2 + Sigma(n.rho_w2) * e.w2, b2 = n.mu_b2 + Sigma(n.rho_b2) * e.b2;
  const auto y = torch::addmm(b2, torch::relu(torch::addmm(b1, x, w1.t())), w2.t());
  const double v = options_.likelihood_sd * options_.likelihood_sd;
  return (y - target).pow(2).sum(1) / (2 * v);  // the Gaussian's constant dropped (no gradient)
}

// For a layer out = u W^T + b with W = mu + sigma * eps, row i's gradient of its own NLL is
// delta_i u_i^T (W) and delta_i (b), delta = dNLL/d(out). Per entry, g_mu^2 / H_mu = g_W^2 sigma^2
// and g_rho^2 / H_rho = g_W^2 eps^2 sigma^2 / 2 (g_rho = g_W eps sigmoid(rho)), so the row's sum is
// sum_o delta_io^2 * (u_i^2 . c_o) with c = sigma^2 (1 + eps^2 / 2): two matrix products a layer.
torch::Tensor VimeBonus::Gains(const torch::Tensor& x, const torch::Tensor& target, const Noise& e) {
  torch::NoGradGuard no_grad;
  const Nets& n = *nets_;
  const auto s_w1 = Sigma(n.rho_w1), s_b1 = Sigma(n.rho_b1), s_w2 = Sigma(n.rho_w2), s_b2 = Sigma(n.rho_b2);
  const auto w1 = n.mu_w1 + s_w1 * e.w1, b1 = n.mu_b1 + s_b1 * e.b1;
  const auto w2 = n.mu_w2 + s_w2 * e.w2, b2 = n.mu_b2 + s_b2 * e.b2;
  const auto pre = torch::addmm(b1, x, w1.t());
  const auto h = torch::relu(pre);
  const auto y = torch::addmm(b2, h, w2.t());
  const auto d2 = (y - target) / (options_.likelihood_sd * options_.likelihood_sd);  // [N, O]
  const auto d1 = torch::matmul(d2, w2) * (pre > 0).to(torch::kFloat32);          // [N, H]
  auto layer = [](const torch::Tensor& d, const torch::Tensor& u, const torch::Tensor& sw, const torch::Tensor& ew,
                  const torch::Tensor& sb, const torch::Tensor& eb) {
    const auto cw = sw.pow(2) * (1 + 0.5 * ew.pow(2)), cb = sb.pow(2) * (1 + 0.5 * eb.pow(2));
    const auto d_sq = d.pow(2);
    return (d_sq * torch::matmul(u.pow(2), cw.t())).sum(1) + torch::matmul(d_sq, cb);
  };
  const auto sum = layer(d1, x, s_w1, e.w1, s_b1, e.b1) + layer(d2, h, s_w2, e.w2, s_b2, e.b2);
  return 0.5 * options_.step_size * options_.step_size * sum;
}

torch::Tensor VimeBonus::Reward(const Transition& step) {
  const auto x = Inputs(step), target = step.next_obs.flatten(1).to(torch::kFloat32);
  const auto gains = Gains(x, target, DrawNoise()).contiguous();
  const int64_t N = x.size(0);
  {  // into the pool (a ring; of a batch larger than the pool, its last rows)
    const int64_t P = options_.pool, keep = std::min(N, P);
    const auto rows = (torch::arange(keep, torch::kInt64) + pool_next_) % P;
    pool_in_.index_copy_(0, rows, x.narrow(0, N - keep, keep));
    pool_out_.index_copy_(0, rows, target.narrow(0, N - keep, keep));
    pool_next_ = (pool_next_ + keep) % P;
    pool_size_ = std::min(pool_size_ + keep, P);
  }
  since_train_ += N;
  const float* g = gains.data_ptr<float>();
  gains_.insert(gains_.end(), g, g + N);
  gain_sum_ += gains.sum().item<double>(), gain_rows_ += N;
  const double norm = Normaliser(Median(std::vector<double>(g, g + N)));
  return (options_.eta / norm) * gains;
}

// VIME's rule (openai/vime, process_samples): the mean of the last median_window batches' median
// gains, the current one's included. Our batches are the trainings' spans and the current one
// is still open, so this step's median stands in for it.
double VimeBonus::Normaliser(double current_median) const {
  double sum = current_median;
  const size_t from = medians_.size() >= static_cast<size_t>(options_.median_window)
                          ? medians_.size() - static_cast<size_t>(options_.median_window) + 1
                          : 0;
  for (size_t i = from; i < medians_.size(); ++i) sum += medians_[i];
  const double mean = sum / static_cast<double>(medians_.size() - from + 1);
  return mean > 0 ? mean : 1.0;
}

void VimeBonus::Train() {
  const double kl_weight = 1.0 / static_cast<double>(pool_size_);
  const int64_t B = std::min(options_.batch, pool_size_);
  for (int64_t s = 0; s < options_.train_steps; ++s) {
    const auto rows = at::randint(pool_size_, {B}, gen_);
    const auto nll = Nll(pool_in_.index_select(0, rows), pool_out_.index_select(0, rows), DrawNoise()).mean();
    const Nets& n = *nets_;
    const double p = options_.prior_sd;
    const auto kl = KlToPrior(n.mu_w1, n.rho_w1, p) + KlToPrior(n.mu_b1, n.rho_b1, p) + KlToPrior(n.mu_w2, n.rho_w2, p) +
                    KlToPrior(n.mu_b2, n.rho_b2, p);
    const auto loss = nll + kl_weight * kl;
    if (!std::isfinite(loss.item<double>())) throw RuntimeError("the vime bonus's ELBO is not finite (lower its \"lr\")");
    optimizer_->zero_grad();
    loss.backward();
    optimizer_->step();
    nll_ = nll.item<double>();
  }
}

void VimeBonus::Update() {
  gain_ = gain_rows_ ? gain_sum_ / static_cast<double>(gain_rows_) : 0.0;
  gain_sum_ = 0, gain_rows_ = 0;
  if (since_train_ < options_.train_every) return;
  since_train_ = 0;
  if (options_.train_steps > 0 && pool_size_ > 0) Train();
  medians_.push_back(Median(std::vector<double>(gains_.begin(), gains_.end())));
  while (static_cast<int64_t>(medians_.size()) > options_.median_window) medians_.pop_front();
  gains_.clear();
}

std::vector<std::pair<std::string, double>> VimeBonus::Stats() const {
  return {{"vime_gain", gain_}, {"vime_median", medians_.empty() ? 0.0 : medians_.back()}, {"vime_nll", nll_}};
}

void VimeBonus::Save(torch::serialize::OutputArchive& archive) const {
  SaveLearned(archive, *nets_, *optimizer_, gen_);
  archive.write("pool_in", pool_in_.narrow(0, 0, pool_size_).clone());
  archive.write("pool_out", pool_out_.narrow(0, 0, pool_size_).clone());
  archive.write("counters", torch::tensor({pool_next_, since_train_}, torch::kInt64));
  archive.write("medians", torch::tensor(std::vector<double>(medians_.begin(), medians_.end()), torch::kFloat64));
  archive.write("gains", torch::from_blob(const_cast<float*>(gains_.data()), {static_cast<int64_t>(gains_.size())}).clone());
  archive.write("stats", torch::tensor({gain_, nll_}, torch::kFloat64));  // what Stats reports until the next update
}

void VimeBonus::Load(torch::serialize::InputArchive& archive) {
  LoadLearned(archive, *nets_, *optimizer_, gen_);
  const auto in = ReadTensor(archive, "pool_in"), out = ReadTensor(archive, "pool_out");
  const auto counters = ReadTensor(archive, "counters"), medians = ReadTensor(archive, "medians");
  const auto gains = ReadTensor(archive, "gains"), stats = ReadTensor(archive, "stats");
  const int64_t P = options_.pool;
  auto bad = [](const std::string& what) { throw RuntimeError("the vime bonus's state in the checkpoint: " + what); };
  if (in.dim() != 2 || out.dim() != 2 || in.size(0) != out.size(0) || in.size(0) > P || in.size(1) != pool_in_.size(1) ||
      out.size(1) != pool_out_.size(1) || in.scalar_type() != torch::kFloat32 || out.scalar_type() != torch::kFloat32)
    bad("the replay pool does not fit this run's (another observation size, or a larger \"pool\")");
  if (!torch::isfinite(in).all().item<bool>() || !torch::isfinite(out).all().item<bool>()) bad("the replay pool is not finite");
  if (counters.numel() != 2 || counters.scalar_type() != torch::kInt64) bad("malformed counters");
  const int64_t next = counters[0].item<int64_t>(), since = counters[1].item<int64_t>();
  if (next < 0 || next >= P || since < 0 || (in.size(0) < P && next != in.size(0))) bad("counters out of range");
  if (medians.dim() != 1 || medians.scalar_type() != torch::kFloat64 || gains.dim() != 1 ||
      gains.scalar_type() != torch::kFloat32 || !torch::isfinite(medians).all().item<bool>() ||
      !torch::isfinite(gains).all().item<bool>() || medians.numel() > options_.median_window ||
      (medians < 0).any().item<bool>() || (gains < 0).any().item<bool>())
    bad("malformed gain history");
  if (stats.numel() != 2 || stats.scalar_type() != torch::kFloat64 || !torch::isfinite(stats).all().item<bool>())
    bad("malformed statistics");
  gain_ = stats[0].item<double>(), nll_ = stats[1].item<double>();
  pool_size_ = in.size(0), pool_next_ = next, since_train_ = since;
  pool_in_.narrow(0, 0, pool_size_).copy_(in);
  pool_out_.narrow(0, 0, pool_size_).copy_(out);
  medians_.assign(medians.data_ptr<double>(), medians.data_ptr<double>() + medians.numel());
  gains_.assign(gains.data_ptr<float>(), gains.data_ptr<float>() + gains.numel());
}

}  // namespace infobot::agents
