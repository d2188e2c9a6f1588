// agents/checkpoint.h — reading infobot checkpoint files. Writing and loading a trainer's whole
// state are Trainer::SaveCheckpoint / LoadCheckpoint (trainer.h), defined in checkpoint.cpp.
//
// A checkpoint is a LibTorch archive holding:
//   metadata    JSON string: format, algorithm, scenario, num_envs, network, shape, heads, bonus
//               (what must match for a checkpoint to continue a run)
//   policy      the network's parameters and buffers (extension heads such as comm's goal
//               predictor with them)
//   optimizer   the optimiser's state
//   generator   the trainer's random generator
//   env_state   uint8 [bytes]: every environment instance's state (Env::SaveState)
//   counters    int64 [3]: env steps, updates, finished episodes
//   obs, goal, hidden   the current observation, goal and recurrent state
//   episodes    float [window x (2 + metrics)]: the episode window (return, length, metrics)
//   bonus       the exploration bonus's state (agents/explore/bonus.h), when the run has one
#pragma once

#include <string>

#include <deque>

#include "agents/env_tensors.h"
#include "agents/pch.h"
#include "core/json_reader.h"

namespace infobot::agents {

// Opens `path` and reads its metadata. `what` names the file in messages ("checkpoint",
// "encoder checkpoint"). RuntimeError when the file is missing, unreadable or not an infobot
// checkpoint.
Json OpenCheckpoint(const std::string& path, const std::string& what, torch::serialize::InputArchive* archive);

// The pieces every agent's checkpoint shares (trainer.h's and random.h's):
// writes `archive` to `path` through a temporary file and a rename (RuntimeError on failure, the
// temporary removed);
void SaveArchiveAtomic(torch::serialize::OutputArchive& archive, const std::string& path);
// refuses a checkpoint whose metadata differs from `want` in one of `keys` (a key missing from an
// older file reads as its value in `absent`, else as missing);
void CheckMetadata(const std::string& path, const Json& meta, const Json& want, const std::vector<std::string>& keys,
                   const Json& absent = Json::object());
// the environments' state (Env::SaveState of every instance) as a uint8 entry "env_state", and back;
void WriteEnvState(torch::serialize::OutputArchive& archive, const scenarios::VectorEnv& env);
void ReadEnvState(torch::serialize::InputArchive& archive, scenarios::VectorEnv& env);
// an entry read into a fresh tensor (InputArchive::read into a defined tensor calls set_(), which
// needs the same dtype);
torch::Tensor ReadTensor(torch::serialize::InputArchive& archive, const std::string& key);
// the episode window as one float tensor, (return, length, metrics...) per episode, and back.
torch::Tensor PackEpisodes(const std::deque<EpisodeRecord>& window);
std::deque<EpisodeRecord> UnpackEpisodes(const torch::Tensor& packed, size_t metrics);

}  // namespace infobot::agents
