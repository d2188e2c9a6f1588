// tests/agents/checkpoint_test.cpp — damaged and hostile checkpoints are refused by name before
// anything uses them: every entry's dtype and shape against this run's, finite values, the
// optimiser's options and state, the counters, the episode window, the file's zip integrity. The
// edited files are valid LibTorch archives (fuzz/archive_tree.h), so each check is reached behind
// LibTorch's own reader, as fuzz/checkpoint_fuzz.cpp reaches it.
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <functional>

#include "agents/a2c.h"
#include "agents/checkpoint.h"
#include "agents/explore/infobot.h"
#include "agents/ppo.h"
#include "fuzz/archive_tree.h"
#include "tests/agents/learning_util.h"

using namespace infobot;
using namespace infobot::agents;
using fuzz::Node;

namespace {

struct Setup {
  explicit Setup(uint64_t seed, bool ppo = false)
      : s(scenarios::MakeScenario("gridworld/tmaze")), env(s, 8, seed) {
    torch::manual_seed(seed);
    policy = Policy(testing::ShapeOf(env), NetworkOptions{});
    if (ppo) {
      PPOOptions o;
      o.n_steps = 8;
      o.minibatches = 2;
      trainer = std::make_unique<PPO>(env, policy, o);
    } else {
      A2COptions o;
      o.common.seed = seed;
      trainer = std::make_unique<A2C>(env, policy, o);
    }
  }
  scenarios::ScenarioPtr s;
  scenarios::VectorEnv env;
  Policy policy{nullptr};
  std::unique_ptr<Trainer> trainer;
};

std::string Write(const std::string& name, const std::string& bytes) {
  const std::string path = "checkpoint_test_" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// A trained trainer's checkpoint as an editable tree.
std::vector<Node> TrainedTree(bool ppo = false) {
  Setup a(3, ppo);
  for (int u = 0; u < 3; ++u) a.trainer->Update();
  const std::string path = "checkpoint_test_base.pt";
  a.trainer->SaveCheckpoint(path);
  auto tree = fuzz::ReadTreeFile(path);
  std::remove(path.c_str());
  return tree;
}

// The largest tensor under `prefix` (an archive level), for edits that must hit real state.
Node* Largest(std::vector<Node>& tree, const std::string& prefix) {
  Node* root = fuzz::FindNode(tree, {prefix});
  REQUIRE(root != nullptr);
  std::vector<std::pair<std::vector<Node>*, size_t>> all;
  fuzz::Flatten(root->children, &all);
  Node* best = nullptr;
  for (auto [list, i] : all) {
    Node& n = (*list)[i];
    if (n.kind == Node::kTensor && (!best || n.tensor.numel() > best->tensor.numel())) best = &n;
  }
  REQUIRE(best != nullptr);
  return best;
}

// Loads `tree` after `edit` into a fresh trainer: the RuntimeError's message.
std::string Refusal(std::vector<Node> tree, const std::function<void(std::vector<Node>&)>& edit, bool ppo = false) {
  edit(tree);
  const std::string path = Write("edited.pt", fuzz::TreeBytes(tree));
  Setup b(9, ppo);
  try {
    b.trainer->LoadCheckpoint(path);
  } catch (const RuntimeError& e) {
    std::remove(path.c_str());
    return e.what();
  }
  std::remove(path.c_str());
  return "(loaded)";
}

}  // namespace

TEST_CASE("a checkpoint read as a tree and written back loads and continues exactly", "[checkpoint]") {
  Setup a(3);
  for (int u = 0; u < 3; ++u) a.trainer->Update();
  a.trainer->SaveCheckpoint("checkpoint_test_a.pt");
  const std::string path = Write("rewritten.pt", fuzz::TreeBytes(fuzz::ReadTreeFile("checkpoint_test_a.pt")));
  Setup b(9);
  b.trainer->LoadCheckpoint(path);
  CHECK(b.trainer->Update().policy_loss == a.trainer->Update().policy_loss);
  std::remove(path.c_str());
  std::remove("checkpoint_test_a.pt");
}

TEST_CASE("a checkpoint whose entries do not fit this run is refused by name", "[checkpoint]") {
  const auto tree = TrainedTree();
  auto policy_tensor = [](std::vector<Node>& t) { return Largest(t, "policy"); };
  CHECK_THAT(Refusal(tree, [&](auto& t) { auto* n = policy_tensor(t); n->tensor = n->tensor.reshape({-1}).slice(0, 1); }),
             Catch::StartsWith("checkpoint checkpoint_test_edited.pt does not fit this run: its policy tensor \""));
  CHECK_THAT(Refusal(tree, [&](auto& t) { auto* n = policy_tensor(t); n->tensor = n->tensor.to(torch::kFloat64); }),
             // LibTorch converts a parameter of another dtype on load (it stays Float): loaded or named.
             Catch::Contains("(loaded)") || (Catch::Contains("its policy tensor") && Catch::Contains("Double")));
  CHECK_THAT(Refusal(tree, [&](auto& t) {
               auto* n = policy_tensor(t);
               n->tensor = n->tensor.clone();
               n->tensor.reshape({-1})[0] = NAN;
             }),
             Catch::Contains("holds non-finite values in its policy tensor"));
  CHECK_THAT(Refusal(tree, [&](auto& t) { auto* n = Largest(t, "optimizer"); n->tensor = n->tensor.slice(0, 0, 5).clone(); }),
             Catch::Contains("does not fit this run: its optimiser state"));
  CHECK_THAT(Refusal(tree, [&](auto& t) {
               auto* n = Largest(t, "optimizer");
               n->tensor = n->tensor.clone();
               n->tensor[0] = INFINITY;
             }),
             Catch::Contains("holds non-finite values in its optimiser state"));
  CHECK_THAT(Refusal(tree, [](auto& t) { fuzz::FindNode(t, {"obs"})->tensor = torch::zeros({3, 2}); }),
             Catch::Contains("its entry \"obs\" is Float [3, 2], this run's is Float [8, "));
  CHECK_THAT(Refusal(tree, [](auto& t) { fuzz::FindNode(t, {"goal"})->tensor = torch::zeros({0}, torch::kInt64); }),
             Catch::Contains("its entry \"goal\" is Long [0]"));
  CHECK_THAT(Refusal(tree, [](auto& t) { fuzz::FindNode(t, {"counters"})->tensor = torch::tensor({5, -1, 2}); }),
             Catch::Contains("negative step, update or episode count"));
  CHECK_THAT(Refusal(tree, [](auto& t) { fuzz::FindNode(t, {"counters"})->tensor = torch::tensor({5.0, 1.0, 2.0}); }),
             Catch::Contains("malformed counters (Float [3], expected Long [3])"));
  CHECK_THAT(Refusal(tree, [](auto& t) { fuzz::FindNode(t, {"episodes"})->tensor = torch::full({8}, NAN); }),
             Catch::Contains("non-finite value in its episode window"));
  CHECK_THAT(Refusal(tree, [](auto& t) { fuzz::FindNode(t, {"episodes"})->tensor = torch::tensor({1.f, 1e10f, 0.f, 0.f}); }),
             Catch::Contains("episode length out of range"));
  CHECK_THAT(Refusal(tree, [](auto& t) { fuzz::FindNode(t, {"episodes"})->tensor = torch::zeros({5}); }),
             Catch::Contains("malformed episode window (Float [5], expected float [k * 4])"));
  // An expanded tensor (one value, stride 0) is read as its logical bytes, never past its storage.
  CHECK_THAT(Refusal(tree, [](auto& t) {
               auto* n = fuzz::FindNode(t, {"env_state"});
               n->tensor = n->tensor.slice(0, 0, 1).expand({n->tensor.numel()});
             }),
             Catch::Contains("state"));
  // A missing entry, and metadata of the wrong type, are named, never a crash.
  CHECK_THAT(Refusal(tree, [](auto& t) { t.erase(t.begin() + 2); }), Catch::StartsWith("checkpoint "));
  CHECK_THAT(Refusal(tree, [](auto& t) {
               Node* meta = fuzz::FindNode(t, {"metadata"});
               Json m = Json::parse(meta->value.toStringRef());
               m.erase("heads");
               m["goal_predictor"] = "yes";
               meta->value = c10::IValue(m.dump());
             }),
             Catch::Contains("(loaded)") || Catch::StartsWith("checkpoint "));
}

TEST_CASE("the optimiser's options stay this run's; Adam state of another shape is refused", "[checkpoint]") {
  // LibTorch 1.13's Optimizer::load reads the state only: a file's learning rate is ignored, so
  // the loaded trainer's next update equals the one from the unedited file.
  Setup a(3);
  for (int u = 0; u < 3; ++u) a.trainer->Update();
  a.trainer->SaveCheckpoint("checkpoint_test_opt.pt");
  auto tree = fuzz::ReadTreeFile("checkpoint_test_opt.pt");
  Node* lr = fuzz::FindNode(tree, {"optimizer", "param_groups", "param_groups/0", "options", "lr"});
  REQUIRE(lr != nullptr);
  lr->value = c10::IValue(0.5);
  const std::string path = Write("lr.pt", fuzz::TreeBytes(tree));
  Setup b(9), c(9);
  b.trainer->LoadCheckpoint(path);
  c.trainer->LoadCheckpoint("checkpoint_test_opt.pt");
  CHECK(b.trainer->Update().policy_loss == c.trainer->Update().policy_loss);
  std::remove(path.c_str());
  std::remove("checkpoint_test_opt.pt");

  const auto adam = TrainedTree(true);
  CHECK_THAT(Refusal(adam, [](auto& t) { auto* n = Largest(t, "optimizer"); n->tensor = n->tensor.reshape({-1}).slice(0, 1).clone(); },
                     true),
             Catch::Contains("does not fit this run: its optimiser state"));
}

TEST_CASE("expanded or aliased parameters and Adam state in a file are loaded as owned copies", "[checkpoint]") {
  // LibTorch's reader keeps a file's strides; a stride-0 exp_avg or weight made Adam's in-place
  // step throw "more than one element of the written-to tensor refers to a single memory
  // location" (fuzz/checkpoint_fuzz.cpp found it). Loaded, they train as their materialised values.
  const auto tree = TrainedTree(true);
  auto expand = [](std::vector<Node>& t, bool materialise) {
    for (const char* prefix : {"optimizer", "policy"}) {
      Node* n = Largest(t, prefix);
      const auto one = n->tensor.reshape({-1}).slice(0, 0, 1);
      n->tensor = materialise ? one.expand(n->tensor.sizes()).clone() : one.expand(n->tensor.sizes());
    }
  };
  auto update_after = [&](bool materialise) {
    auto t = tree;
    expand(t, materialise);
    const std::string path = Write(materialise ? "dense.pt" : "expanded.pt", fuzz::TreeBytes(t));
    Setup b(9, true);
    b.trainer->LoadCheckpoint(path);
    std::remove(path.c_str());
    return b.trainer->Update().policy_loss;
  };
  double expanded = 0;
  REQUIRE_NOTHROW(expanded = update_after(false));
  CHECK(expanded == update_after(true));
}

TEST_CASE("a damaged checkpoint file is refused before LibTorch reads it", "[checkpoint]") {
  Setup a(3);
  a.trainer->Update();
  a.trainer->SaveCheckpoint("checkpoint_test_good.pt");
  std::ifstream in("checkpoint_test_good.pt", std::ios::binary);
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Setup reference(9);
  reference.trainer->LoadCheckpoint("checkpoint_test_good.pt");
  const double next = reference.trainer->Update().policy_loss;
  // A flipped bit every 997 bytes: refused by name, or (where it hit only alignment padding, which
  // no check reads) a load that continues exactly as the good file does.
  int refused = 0, tries = 0;
  for (size_t at = 0; at < good.size(); at += 997, ++tries) {
    std::string bad = good;
    bad[at] ^= 0x10;
    const std::string path = Write("flipped.pt", bad);
    Setup b(9);
    INFO("byte " << at);
    try {
      b.trainer->LoadCheckpoint(path);
      CHECK(b.trainer->Update().policy_loss == next);
    } catch (const RuntimeError& e) {
      ++refused;
      CHECK_THAT(e.what(), Catch::Contains("is corrupt or not an infobot checkpoint"));
    }
    std::remove(path.c_str());
  }
  CHECK(refused > tries / 2);
  // The encoder loader checks its file the same way, and the shapes of what it loads.
  std::string cut = good.substr(0, good.size() - 100);
  const std::string path = Write("cut.pt", cut);
  CHECK_THROWS_WITH(InfoBotBonus::FromCheckpoint(path, testing::ShapeOf(a.env), 1.0),
                    Catch::StartsWith("encoder checkpoint checkpoint_test_cut.pt is corrupt"));
  auto tree = fuzz::ReadTreeFile("checkpoint_test_good.pt");
  Node* w = Largest(tree, "policy");
  w->tensor = w->tensor.reshape({-1}).slice(0, 3).clone();
  const std::string edited = Write("encoder.pt", fuzz::TreeBytes(tree));
  CHECK_THROWS_WITH(InfoBotBonus::FromCheckpoint(edited, testing::ShapeOf(a.env), 1.0),
                    Catch::Contains("does not fit this run: its policy tensor"));
  // Metadata of the wrong type is named (the fuzzer found a number where a flag belongs).
  tree = fuzz::ReadTreeFile("checkpoint_test_good.pt");
  Node* meta = fuzz::FindNode(tree, {"metadata"});
  Json m = Json::parse(meta->value.toStringRef());
  m["obs_norm"] = 1;
  meta->value = c10::IValue(m.dump());
  const std::string typed = Write("encoder.pt", fuzz::TreeBytes(tree));
  CHECK_THROWS_WITH(InfoBotBonus::FromCheckpoint(typed, testing::ShapeOf(a.env), 1.0),
                    Catch::Contains("has malformed metadata: its obs_norm is 1, expected true or false"));
  for (const char* f : {"checkpoint_test_good.pt", "checkpoint_test_cut.pt", "checkpoint_test_encoder.pt"}) std::remove(f);
}

TEST_CASE("a tensor whose sizes and strides reach past its storage is refused before it is read", "[checkpoint]") {
  // LibTorch's reader builds tensors from the file's sizes, strides and offset unchecked; the
  // checkpoint fuzzer found a parameter that segfaulted the finiteness check.
  torch::Tensor t = torch::zeros({4});
  CHECK_NOTHROW(CheckInStorage(t, "x"));
  CHECK_NOTHROW(CheckInStorage(torch::zeros({3, 4}).transpose(0, 1), "x"));
  CHECK_NOTHROW(CheckInStorage(torch::zeros({1}).expand({5, 7}), "x"));
  CHECK_NOTHROW(CheckInStorage(torch::zeros({0}), "x"));
  const int64_t size8[] = {8}, stride1[] = {1};
  t.unsafeGetTensorImpl()->set_sizes_and_strides(c10::IntArrayRef(size8), c10::IntArrayRef(stride1));
  CHECK_THROWS_WITH(CheckInStorage(t, "entry x"), Catch::StartsWith("entry x points past the end of its storage"));
  torch::Tensor u = torch::zeros({4});
  u.unsafeGetTensorImpl()->set_storage_offset(2);
  CHECK_THROWS_WITH(CheckInStorage(u, "entry u"), Catch::Contains("points past the end of its storage"));
}

TEST_CASE("a cnn checkpoint from before network.conv existed loads: its convolutions are the default ones",
          "[checkpoint]") {
  auto s = scenarios::MakeScenario("atari/breakout");
  NetworkOptions o;
  o.body = "cnn";  // the default convolutions: what every cnn checkpoint ran before "conv" was written
  auto make = [&](scenarios::VectorEnv& env) {
    torch::manual_seed(1);
    return std::make_unique<A2C>(env, Policy(testing::ShapeOf(env), o), A2COptions{});
  };
  scenarios::VectorEnv env(s, 2, 1);
  auto a = make(env);
  a->Update();
  a->SaveCheckpoint("checkpoint_test_cnn.pt");
  auto tree = fuzz::ReadTreeFile("checkpoint_test_cnn.pt");
  std::remove("checkpoint_test_cnn.pt");
  auto with_conv = [&](const Json* conv) {
    auto t = tree;
    Node* meta = fuzz::FindNode(t, {"metadata"});
    Json m = Json::parse(meta->value.toStringRef());
    REQUIRE(m["network"].contains("conv"));
    if (conv)
      m["network"]["conv"] = *conv;
    else
      m["network"].erase("conv");
    meta->value = c10::IValue(m.dump());
    return Write("cnn_edited.pt", fuzz::TreeBytes(t));
  };
  scenarios::VectorEnv env2(s, 2, 1);
  auto b = make(env2);
  const std::string old = with_conv(nullptr);
  CHECK_NOTHROW(b->LoadCheckpoint(old));
  const Json other = Json::array({Json{{"channels", 8}, {"kernel", 3}}});
  scenarios::VectorEnv env3(s, 2, 1);
  auto c = make(env3);
  const std::string changed = with_conv(&other);
  CHECK_THROWS_WITH(c->LoadCheckpoint(changed), Catch::Contains("network"));
  std::remove(changed.c_str());
}
