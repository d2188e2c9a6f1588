// particles/mordatch.h — "particles/mordatch": the grounded-communication game of Mordatch & Abbeel
// (2018), in our Box2D particle world.
//
// N agents (default 3) and M landmarks (default 3), each landmark a distinct (colour, shape) pair
// from C colours (red, green, blue) and S shapes (circle, square, triangle; default 2). Every agent
// has a private goal about ANOTHER agent — the targets form a random derangement, so every agent is
// the subject of exactly one goal and goals never conflict:
//   goto    agent j must reach landmark l        error = || p_j - p_l ||
//   lookat  agent j must gaze at landmark l      error = 1 - cos(gaze_j - angle(p_l - p_j))
//   nothing agent j must stay still              error = || v_j ||
// Only the goal's owner sees it, so the team needs to talk. Goal types are drawn uniformly; the
// landmark uniformly among those whose composition the split allows.
// Shared reward, every step, to every agent:
//   physical = - mean over agents of their goal's error
//   reward   = physical - movement_cost * mean_i |u_i|^2 - utterance_cost * (fraction of agents that spoke)
// (|u| is the action's norm: 1 for a discrete move, 0 for "none"). No termination; truncated at
// `max_steps` (32).
//
// Splits (`split`): a composition is (goal type in {goto = 0, lookat = 1}, colour c, shape s). It is
// held out for testing when (type + c + s) mod 3 == 0; with the defaults (3 colours, 2 shapes) the
// test set is {goto red circle, goto blue square, lookat green square, lookat blue circle}, the
// other 8 are training compositions. Every pair of (type, colour, shape) values still occurs in
// training, so the test split measures composition, not unseen words. "train" and "test" draw only
// their own compositions ("nothing" goals occur in both); "all" draws any.
//
// Actions per agent, in this order: discrete [move (5) if movement "discrete", speak (V, or V + 1
// with `silence`: the last says nothing), gaze (8 directions k * 45 degrees) if gaze "discrete"];
// continuous [move (2) if movement "continuous", gaze (1: angle = pi * a) if gaze "continuous"],
// clipped to [-1, 1].
//
// Observation of agent i (egocentric positions: relative to the agent, world axes), with
// L = 2 + C + S and K = N - 1 other agents taken in index order skipping i:
//   [0, 2)                    own velocity
//   [2, 4)                    own gaze (cos, sin)
//   [4, 4 + M L)              per landmark: relative position (2), colour one-hot (C), shape one-hot (S)
//   [.., + 6 K)               per other agent: relative position (2), velocity (2), gaze (cos, sin)
//   [.., + 3 + K + C + S)     own private goal: type one-hot (goto, lookat, nothing), the target
//                             agent one-hot over the K others, the landmark's colour and shape
//                             one-hot (zeros for "nothing")
//   [.., + K V)               received utterances, only with message_channel "observation"
// Goal channel (message_channel "goal", the default): the K received utterances, one-hot V each
// (zeros when silent or withheld by the delivery mask). With defaults: observation 4 + 3*7 + 12 +
// 10 = 47, goal 40.
//
// Metrics (per episode, means over its steps): physical_reward; goto_part, lookat_part,
// nothing_part (the contributions of each goal type's agents; they add up to physical_reward);
// goto_share, lookat_share, nothing_share (fraction of agents holding each type); utterance_rate
// (fraction of agent-steps with a non-silent utterance). The mean physical reward of one goal type
// over many episodes is mean(part) / mean(share).
#pragma once

#include "scenarios/scenario.h"

namespace infobot::particles {

enum class GoalType { kGoto = 0, kLookAt = 1, kNothing = 2 };

// True when (type, colour, shape) is held out for the test split (goto and lookat only).
inline bool IsTestComposition(int type, int colour, int shape) { return (type + colour + shape) % 3 == 0; }

scenarios::ParamTable MordatchTable();
scenarios::ScenarioPtr MakeMordatch(const scenarios::Params& p, const std::string& path);

}  // namespace infobot::particles
