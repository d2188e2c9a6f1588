// agents/checkpoint.cpp — see checkpoint.h: the trainer's whole state to and from one file.
#include "agents/checkpoint.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include "agents/trainer.h"
#include "core/error.h"
#include "core/files.h"

namespace infobot::agents {

Json OpenCheckpoint(const std::string& path, const std::string& what, torch::serialize::InputArchive* archive) {
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw RuntimeError(what + " " + path + " does not exist or is not readable");
  }
  try {
    archive->load_from(path);
  } catch (const c10::Error& e) {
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
              {"bonus", bonus_ ? bonus_->name() : "none"}};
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
  return x;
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

std::deque<EpisodeRecord> UnpackEpisodes(const torch::Tensor& t, size_t metrics) {
  std::deque<EpisodeRecord> log;
  const float* p = t.data_ptr<float>();
  const auto stride = static_cast<int64_t>(2 + metrics);
  for (int64_t i = 0; i + stride <= t.numel(); i += stride) {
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
    if (have != want[key])
      throw RuntimeError("checkpoint " + path + " does not match this run: its " + key + " is " +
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
  SaveArchiveAtomic(archive, path);
}

void Trainer::LoadCheckpoint(const std::string& path) {
  torch::serialize::InputArchive archive;
  Json meta = OpenCheckpoint(path, "checkpoint", &archive);
  // Keys added to the format later read as their "absent" value in older files; those files named
  // their one possible head with a flag.
  if (!meta.contains("heads") && meta.value("goal_predictor", false)) meta["heads"] = {"goal_predictor"};
  // Files from before the bonus state was saved hold none: such a run continues with fresh counts.
  const bool bonus_state = meta.contains("bonus");
  if (!bonus_state && bonus_) meta["bonus"] = bonus_->name();
  CheckMetadata(path, meta, Metadata(), {"format", "algorithm", "scenario", "num_envs", "network", "shape", "heads", "bonus"},
                {{"heads", Json::array()}, {"bonus", "none"}});
  if (!bonus_state && bonus_)
    std::cerr << "note: checkpoint " << path << " predates saved bonus state; the " << bonus_->name()
              << " bonus continues with fresh visit counts, so this run does not continue the exact trajectory\n";
  try {
    torch::serialize::InputArchive net, opt;
    archive.read("policy", net);
    policy_->load(net);
    FlattenParameters();  // loading gave the parameters new storage: point them back into the buffer
    archive.read("optimizer", opt);
    optimizer_->load(opt);
    auto fresh = [&](const char* key) { return ReadTensor(archive, key); };
    gen_.set_state(fresh("generator"));
    ReadEnvState(archive, env_);
    const auto counters = fresh("counters");
    env_steps_ = counters[0].item<int64_t>();
    updates_ = counters[1].item<int64_t>();
    episodes_ = counters[2].item<int64_t>();
    obs_ = fresh("obs");
    goal_ = fresh("goal");
    if (hidden_.defined()) hidden_ = fresh("hidden");
    episode_log_ = UnpackEpisodes(fresh("episodes"), env_.info().metric_names.size());
    if (bonus_ && bonus_state) {
      torch::serialize::InputArchive b;
      archive.read("bonus", b);
      bonus_->Load(b);
    }
  } catch (const c10::Error& e) {
    throw RuntimeError("checkpoint " + path + " is incomplete or corrupt: " + std::string(e.what_without_backtrace()));
  }
}

}  // namespace infobot::agents
