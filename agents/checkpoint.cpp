// agents/checkpoint.cpp — see checkpoint.h: the trainer's whole state to and from one file.
#include "agents/checkpoint.h"

#include <cstdio>
#include <cstring>
#include <cmath>
#include <fstream>
#include <map>
#include <iostream>
#include <sstream>

#include "agents/trainer.h"
#include "core/error.h"
#include "core/files.h"
#include "core/zip_check.h"

namespace infobot::agents {

Json OpenCheckpoint(const std::string& path, const std::string& what, torch::serialize::InputArchive* archive) {
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw RuntimeError(what + " " + path + " does not exist or is not readable");
    std::ostringstream s;
    s << in.rdbuf();
    if (in.bad()) throw RuntimeError(what + " " + path + " cannot be read");
    bytes = s.str();
  }
  // LibTorch's reader trusts the file (a damaged one can crash it): the zip is checked first.
  CheckZipIntegrity(bytes, what + " " + path);
  try {
    archive->load_from(bytes.data(), bytes.size());
  } catch (const std::exception& e) {  // c10::Error, and TorchScript's parse errors in a damaged file
    throw RuntimeError(what + " " + path + " is corrupt or not an infobot checkpoint (cannot be read as one)");
  }
  c10::IValue meta_value;
  if (!archive->try_read("metadata", meta_value) || !meta_value.isString())
    throw RuntimeError(what + " " + path + " has no infobot metadata (not an infobot checkpoint)");
  const Json meta = Json::parse(meta_value.toStringRef(), nullptr, false);
  if (meta.is_discarded() || !meta.is_object())
    throw RuntimeError(what + " " + path + " has unreadable infobot metadata (not an infobot checkpoint)");
  return meta;
}

Json Trainer::Metadata() const {
  return Json{{"format", "infobot-checkpoint-2"},
              {"algorithm", algorithm()},
              {"scenario", env_.info().name},
              {"num_envs", env_.num_envs()},
              {"network", policy_->options().ToJson()},
              {"shape", policy_->shape().ToJson()},
              {"heads", heads_},
              {"bonus", bonus_ ? bonus_->name() : "none"},
              {"goal_provider", goal_provider_ != nullptr},
              {"obs_norm", policy_->obs_norm()},
              {"algorithm_state", HasAlgorithmState()}};
}

void WriteEnvState(torch::serialize::OutputArchive& archive, const scenarios::VectorEnv& env) {
  const auto state = env.SaveState();
  archive.write("env_state", torch::from_blob(const_cast<uint8_t*>(state.data()), {static_cast<int64_t>(state.size())},
                                              torch::kUInt8)
                                 .clone());
}

void ReadEnvState(torch::serialize::InputArchive& archive, scenarios::VectorEnv& env) {
  const auto t = ReadTensor(archive, "env_state");
  std::vector<uint8_t> bytes(t.data_ptr<uint8_t>(), t.data_ptr<uint8_t>() + t.numel());
  env.LoadState(bytes);
}

torch::Tensor ReadTensor(torch::serialize::InputArchive& archive, const std::string& key) {
  torch::Tensor x;
  archive.read(key, x);
  CheckInStorage(x, "checkpoint entry \"" + key + "\"");
  // Contiguous: a file may hold any strides (an expanded tensor's storage is smaller than numel).
  return x.contiguous();
}

namespace {

// "float [4, 17]" for messages.
std::string Describe(const torch::Tensor& t) {
  if (!t.defined()) return "nothing";
  std::string s = std::string(c10::toString(t.scalar_type())) + " [";
  for (int64_t d = 0; d < t.dim(); ++d) s += (d ? ", " : "") + std::to_string(t.size(d));
  return s + "]";
}

}  // namespace

void CheckInStorage(const torch::Tensor& t, const std::string& what) {
  // LibTorch's reader builds a tensor from the file's sizes, strides and offset without checking
  // them against the storage it read (fuzz/checkpoint_fuzz.cpp found the segfault).
  if (!t.defined() || t.numel() == 0) return;
  int64_t last = t.storage_offset();
  bool ok = last >= 0;
  for (int64_t d = 0; d < t.dim() && ok; ++d) {
    ok = t.stride(d) >= 0 && t.stride(d) <= (int64_t{1} << 40) && t.size(d) <= (int64_t{1} << 40);
    last += (t.size(d) - 1) * t.stride(d);
  }
  const auto have = static_cast<int64_t>(t.storage().nbytes() / static_cast<size_t>(t.element_size()));
  if (!ok || !t.storage().data() || last >= have)
    throw RuntimeError(what + " points past the end of its storage (a damaged or crafted file)");
}

namespace {

void CheckLike(const torch::Tensor& t, const torch::Tensor& like, const std::string& file, const std::string& what) {
  if (!t.defined() || t.scalar_type() != like.scalar_type() || t.sizes() != like.sizes())
    throw RuntimeError(file + " does not fit this run: its " + what + " is " + Describe(t) + ", this run's is " +
                       Describe(like));
  CheckInStorage(t, file + " is corrupt: its " + what);
  if (t.is_floating_point() && !torch::isfinite(t).all().item<bool>())
    throw RuntimeError(file + " holds non-finite values in its " + what);
}

}  // namespace

torch::Tensor ReadLike(torch::serialize::InputArchive& archive, const std::string& key, const torch::Tensor& like,
                       const std::string& file) {
  torch::Tensor t = ReadTensor(archive, key);
  CheckLike(t, like, file, "entry \"" + key + "\"");
  return t.contiguous();
}

void LoadModule(torch::serialize::InputArchive& archive, const std::string& key, torch::nn::Module& module,
                const std::string& file) {
  std::vector<std::pair<std::string, torch::Tensor>> want;  // empty tensors of this run's dtype and shape
  for (const auto& p : module.named_parameters(true)) want.emplace_back(p.key(), torch::empty_like(p.value()));
  for (const auto& b : module.named_buffers(true)) want.emplace_back(b.key(), torch::empty_like(b.value()));
  torch::serialize::InputArchive sub;
  archive.read(key, sub);
  module.load(sub);
  std::map<std::string, torch::Tensor> have;
  for (const auto& p : module.named_parameters(true)) have[p.key()] = p.value();
  for (const auto& b : module.named_buffers(true)) have[b.key()] = b.value();
  for (const auto& [name, like] : want) CheckLike(have[name], like, file, key + " tensor \"" + name + "\"");
  // LibTorch's reader set_()s each parameter onto the file's tensor, strides included: a stride-0
  // or aliased entry would make the optimiser's in-place step fail (or write one value twice).
  torch::NoGradGuard no_grad;
  for (auto& [name, t] : have) t.set_(t.clone(at::MemoryFormat::Contiguous));
}

void LoadOptimizer(torch::serialize::InputArchive& archive, const std::string& key, torch::optim::Optimizer& optimizer,
                   const std::string& file) {
  const size_t groups_before = optimizer.param_groups().size();
  torch::serialize::InputArchive sub;
  archive.read(key, sub);
  // LibTorch 1.13 reads the state only: the options (lr, eps, ...) stay this run's.
  optimizer.load(sub);
  auto& groups = optimizer.param_groups();
  if (groups.size() != groups_before) throw RuntimeError(file + " holds another number of optimiser parameter groups");
  for (size_t g = 0; g < groups.size(); ++g) {
    for (const auto& p : groups[g].params()) {
      auto found = optimizer.state().find(c10::guts::to_string(p.unsafeGetTensorImpl()));
      if (found == optimizer.state().end()) continue;  // no step taken yet
      const std::string what = "optimiser state";
      // Checked, then owned: a fresh contiguous copy, since the optimiser updates its state in
      // place and a file may hold it expanded (stride 0) or aliased with another entry.
      auto own = [&](const torch::Tensor& t, bool required) {
        if (required || t.defined()) CheckLike(t, p, file, what);
        return t.defined() ? t.clone(at::MemoryFormat::Contiguous) : t;
      };
      if (auto* r = dynamic_cast<torch::optim::RMSpropParamState*>(found->second.get())) {
        if (r->step() < 0) throw RuntimeError(file + " holds a negative optimiser step count");
        r->square_avg(own(r->square_avg(), true));
        r->momentum_buffer(own(r->momentum_buffer(), false));
        r->grad_avg(own(r->grad_avg(), false));
      } else if (auto* a = dynamic_cast<torch::optim::AdamParamState*>(found->second.get())) {
        if (a->step() < 0) throw RuntimeError(file + " holds a negative optimiser step count");
        a->exp_avg(own(a->exp_avg(), true));
        a->exp_avg_sq(own(a->exp_avg_sq(), true));
        a->max_exp_avg_sq(own(a->max_exp_avg_sq(), false));
      }
    }
  }
}

void ReadEntries(const std::string& file, const std::function<void()>& read) {
  try {
    read();
  } catch (const RuntimeError&) {
    throw;
  } catch (const c10::Error& e) {
    throw RuntimeError(file + " is incomplete or corrupt: " + std::string(e.what_without_backtrace()));
  } catch (const std::exception& e) {  // TorchScript's own errors in a damaged file
    throw RuntimeError(file + " is incomplete or corrupt: " + std::string(e.what()));
  }
}

std::array<int64_t, 3> ReadCounters(torch::serialize::InputArchive& archive, const std::string& file) {
  const torch::Tensor c = ReadTensor(archive, "counters");
  if (c.scalar_type() != torch::kInt64 || c.dim() != 1 || c.numel() != 3)
    throw RuntimeError(file + " holds malformed counters (" + Describe(c) + ", expected Long [3])");
  const std::array<int64_t, 3> out{c[0].item<int64_t>(), c[1].item<int64_t>(), c[2].item<int64_t>()};
  for (int64_t v : out)
    if (v < 0) throw RuntimeError(file + " holds a negative step, update or episode count");
  return out;
}

torch::Tensor PackEpisodes(const std::deque<EpisodeRecord>& log) {
  std::vector<float> flat;
  for (const auto& e : log) {
    flat.push_back(e.ret);
    flat.push_back(static_cast<float>(e.length));
    flat.insert(flat.end(), e.metrics.begin(), e.metrics.end());
  }
  auto episodes = torch::zeros({static_cast<int64_t>(flat.size())}, torch::kFloat32);
  if (!flat.empty()) std::memcpy(episodes.data_ptr<float>(), flat.data(), sizeof(float) * flat.size());
  return episodes;
}

std::deque<EpisodeRecord> UnpackEpisodes(const torch::Tensor& t, size_t metrics, const std::string& file) {
  const auto stride = static_cast<int64_t>(2 + metrics);
  if (t.scalar_type() != torch::kFloat32 || t.dim() != 1 || t.numel() % stride != 0)
    throw RuntimeError(file + " holds a malformed episode window (" + Describe(t) + ", expected float [k * " +
                       std::to_string(stride) + "])");
  std::deque<EpisodeRecord> log;
  const auto c = t.contiguous();
  const float* p = c.data_ptr<float>();
  for (int64_t i = 0; i < c.numel(); i += stride) {
    for (int64_t k = 0; k < stride; ++k)
      if (!std::isfinite(p[i + k])) throw RuntimeError(file + " holds a non-finite value in its episode window");
    if (p[i + 1] < 0 || p[i + 1] >= 2147483648.f)
      throw RuntimeError(file + " holds an episode length out of range in its episode window");
    EpisodeRecord r;
    r.ret = p[i];
    r.length = static_cast<int>(p[i + 1]);
    r.metrics.assign(p + i + 2, p + i + 2 + metrics);
    log.push_back(std::move(r));
  }
  return log;
}

void CheckMetadata(const std::string& path, const Json& meta, const Json& want, const std::vector<std::string>& keys,
                   const Json& absent) {
  for (const std::string& key : keys) {
    const Json& have = meta.contains(key) ? meta[key] : (absent.contains(key) ? absent[key] : Json());
    // The setting behind the keys whose name is not the experiment file's.
    static const std::map<std::string, std::string> kSetting = {
        {"goal_provider", " (agent.goal)"},
        {"obs_norm", " (ppo's normalize_obs)"},
        {"algorithm_state", " (ppo's normalize_reward)"},
        {"replay_capacity", " (sac's buffer_size)"}};
    const auto hint = kSetting.find(key);
    if (have != want[key])
      throw RuntimeError("checkpoint " + path + " does not match this run: its " + key +
                         (hint == kSetting.end() ? std::string() : hint->second) + " is " +
                         (have.is_null() ? std::string("missing") : have.dump()) + ", this run's is " +
                         want[key].dump());
  }
}

void SaveArchiveAtomic(torch::serialize::OutputArchive& archive, const std::string& path) {
  // Serialised in memory first: LibTorch's file writer throws from its destructor when a write
  // fails (std::terminate on a full disk); WriteFileAtomic reports the failure and keeps the
  // previous checkpoint.
  std::ostringstream bytes;
  archive.save_to(bytes);
  WriteFileAtomic(path, bytes.str());
}

void Trainer::SaveCheckpoint(const std::string& path) const {
  torch::serialize::OutputArchive archive;
  archive.write("metadata", c10::IValue(Metadata().dump()));
  torch::serialize::OutputArchive net;
  policy_->save(net);
  archive.write("policy", net);
  torch::serialize::OutputArchive opt;
  optimizer_->save(opt);
  archive.write("optimizer", opt);
  archive.write("generator", gen_.get_state());
  WriteEnvState(archive, env_);
  archive.write("counters", torch::tensor({env_steps_, updates_, episodes_}, torch::kInt64));
  archive.write("obs", obs_);
  archive.write("goal", goal_);
  if (hidden_.defined()) archive.write("hidden", hidden_);
  archive.write("episodes", PackEpisodes(episode_log_));  // so reported means continue seamlessly
  if (bonus_) {
    torch::serialize::OutputArchive b;
    bonus_->Save(b);
    archive.write("bonus", b);
  }
  if (goal_provider_) {
    torch::serialize::OutputArchive g;
    goal_provider_->Save(g);
    archive.write("goal_provider", g);
  }
  if (HasAlgorithmState()) {
    torch::serialize::OutputArchive a;
    SaveAlgorithmState(a);
    archive.write("algorithm_state", a);
  }
  SaveArchiveAtomic(archive, path);
}

void Trainer::LoadCheckpoint(const std::string& path) {
  torch::serialize::InputArchive archive;
  Json meta = OpenCheckpoint(path, "checkpoint", &archive);
  // Keys added to the format later read as their "absent" value in older files; those files named
  // their one possible head with a flag.
  if (!meta.contains("heads") && meta.contains("goal_predictor") && meta["goal_predictor"] == true)
    meta["heads"] = {"goal_predictor"};
  // Files from before the bonus state was saved hold none: such a run continues with fresh counts.
  const bool bonus_state = meta.contains("bonus");
  // The network as this version writes it (keys added later, such as the cnn body's "conv", take
  // their defaults, which are what older files ran).
  if (meta.contains("network") && meta["network"].is_object()) {
    try {
      meta["network"] = NetworkOptions::FromJson(meta["network"], "/checkpoint/network").ToJson();
    } catch (const ConfigError&) {  // left as it is: the comparison below names the difference
    }
  }
  if (!bonus_state && bonus_) meta["bonus"] = bonus_->name();
  CheckMetadata(path, meta, Metadata(), {"format", "algorithm", "scenario", "num_envs", "network", "shape", "heads", "bonus", "goal_provider",
                                         "obs_norm", "algorithm_state"},
                {{"heads", Json::array()}, {"bonus", "none"}, {"goal_provider", false}, {"obs_norm", false},
                 {"algorithm_state", false}});
  if (!bonus_state && bonus_)
    std::cerr << "note: checkpoint " << path << " predates saved bonus state; the " << bonus_->name()
              << " bonus continues with fresh visit counts, so this run does not continue the exact trajectory\n";
  const std::string file = "checkpoint " + path;
  ReadEntries("checkpoint " + path, [&] {
    LoadModule(archive, "policy", *policy_, file);
    if (policy_->obs_norm()) {  // finite already (LoadModule); a variance must also be >= 0, a count > 0
      const auto stats = policy_->obs_norm_stats();
      if (!(stats->count() > 0 && (stats->var() >= 0).all().item<bool>()))
        throw RuntimeError(file + " holds observation statistics with a negative variance or count");
    }
    FlattenParameters();  // loading gave the parameters new storage: point them back into the buffer
    LoadOptimizer(archive, "optimizer", *optimizer_, file);
    gen_.set_state(ReadTensor(archive, "generator"));
    ReadEnvState(archive, env_);
    const auto counters = ReadCounters(archive, file);
    env_steps_ = counters[0];
    updates_ = counters[1];
    episodes_ = counters[2];
    obs_ = ReadLike(archive, "obs", obs_, file);
    goal_ = ReadLike(archive, "goal", goal_, file);
    if (hidden_.defined()) hidden_ = ReadLike(archive, "hidden", hidden_, file);
    episode_log_ = UnpackEpisodes(ReadTensor(archive, "episodes"), env_.info().metric_names.size(), file);
    if (bonus_ && bonus_state) {
      torch::serialize::InputArchive b;
      archive.read("bonus", b);
      bonus_->Load(b);
    }
    if (goal_provider_) {
      torch::serialize::InputArchive g;
      archive.read("goal_provider", g);
      goal_provider_->Load(g, file);
    }
    if (HasAlgorithmState()) {
      torch::serialize::InputArchive a;
      archive.read("algorithm_state", a);
      LoadAlgorithmState(a, file);
    }
  });
}

}  // namespace infobot::agents
