// scenarios/space.h — declared spaces: discrete, multi-discrete and box (Gymnasium's vocabulary).
//
// Observations and goals are boxes of float32. An agent's action is a multi-discrete part
// (int32 per component; a plain discrete action is one component) and a box part (float32), either
// of which may be empty: the particle world's "move (5) + speak (V) + gaze angle" is
// MultiDiscrete{5, V+1} + Box{1}.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/rng.h"

namespace infobot::scenarios {

class Space {
 public:
  enum class Kind { kDiscrete, kMultiDiscrete, kBox };

  static Space Discrete(int32_t n);
  static Space MultiDiscrete(std::vector<int32_t> nvec);
  static Space Box(std::vector<int> shape, float low = -std::numeric_limits<float>::infinity(),
                   float high = std::numeric_limits<float>::infinity());
  static Space Empty() { return Box({0}); }

  Kind kind() const { return kind_; }
  const std::vector<int32_t>& nvec() const { return nvec_; }
  const std::vector<int>& shape() const { return shape_; }
  float low() const { return low_; }
  float high() const { return high_; }
  // Components: 1 for discrete, nvec.size() for multi-discrete, prod(shape) for a box.
  int size() const { return size_; }
  bool is_discrete() const { return kind_ != Kind::kBox; }

  bool Contains(const int32_t* x) const;  // discrete kinds
  bool Contains(const float* x) const;    // box: finite and within [low, high]
  std::string ToString() const;           // "Discrete(4)", "Box([7, 7, 3], 0, 10)"

  // A uniform sample, the one rule every random actor uses (the random agent, `render`, the
  // conformance suite, the benchmarks). Discrete kinds: size() ints, component k uniform over
  // [0, nvec[k]). Box: size() floats uniform over [low, high], a side whose bound is infinite
  // taking +-`unbounded` instead.
  void Sample(Rng& rng, int32_t* out) const;
  void Sample(Rng& rng, float* out, float unbounded = 1.f) const;

 private:
  Kind kind_ = Kind::kBox;
  std::vector<int32_t> nvec_;
  std::vector<int> shape_;
  float low_ = 0, high_ = 0;
  int size_ = 0;
};

// What one agent sees, receives as side information, and does.
struct AgentSpec {
  std::string name;                          // "agent", "speaker", "listener", "agent_0"...
  Space observation = Space::Empty();        // box
  Space goal = Space::Empty();               // box; the bottleneck's side information (may be empty)
  Space discrete_actions = Space::MultiDiscrete({});
  Space continuous_actions = Space::Empty(); // box
  // > 0 when the goal channel holds messages received from other agents: that many equal blocks,
  // one per speaker (in agent order, skipping this agent). A listener gate (comm/gate.h) withholds
  // blocks; 0 means the goal channel is not messages.
  int message_blocks = 0;
  // The discrete action component that is an utterance (-1: the agent does not speak), and the
  // symbol of that component that means silence (-1: none).
  int utterance_component = -1;
  int silent_symbol = -1;
  // Non-empty when the goal channel holds an instruction (gridworld/puddle): the words of its fixed
  // vocabulary, index 0 being the padding token "<pad>". The goal box is then [L + 1]: L token ids
  // (as floats, in [0, size)), padded with 0 after the instruction, followed by its length in
  // [1, L]. The agents' instruction encoder (agents/instruction.h) reads it.
  std::vector<std::string> goal_vocabulary;
};

}  // namespace infobot::scenarios
