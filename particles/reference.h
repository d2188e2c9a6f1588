// particles/reference.h — "particles/reference": MPE's simple_reference, rule for rule.
//
// Two agents and three landmarks (MPE's fixed colours: red, green, blue). Each episode every agent
// is given a target landmark for the OTHER agent (drawn uniformly), so each must tell the other
// where to go while going where it is told. Shared reward, every step, to both agents:
//     r = - sum over agents k of || p_other(k) - p_target(k) ||^2
// (MPE's per-agent reward -dist^2, summed because the world is collaborative). No termination;
// episodes are truncated at `max_steps` (25 by convention). Positions are drawn uniformly in
// [-1, 1]^2, velocities and utterances start at zero. No entity collides in MPE, so `contacts`
// defaults to "none" (the contact-free path); "box2d" makes the two agents rigid.
//
// Agent k (k = 0, 1; "agent_0", "agent_1"):
//   actions   MultiDiscrete{5, V} (move, speak), or with movement "continuous" MultiDiscrete{V} +
//             Box(2); with `silence` the speak head has V + 1 entries, the last saying nothing.
//   observation (MPE's 21-vector with V = 10, in its order):
//     [0, 2)    own velocity
//     [2, 8)    the three landmarks' positions relative to the agent (landmark 0, 1, 2)
//     [8, 11)   the colour (RGB) of the landmark the OTHER agent must reach
//     [11, 11+V) the other agent's last utterance, one-hot; only with message_channel "observation"
//   goal channel: the other agent's last utterance, one-hot V (message_channel "goal"), else empty.
// Metrics: final_distance (mean over agents of the distance from the other agent to its target at
// the episode's last step), mean_distance (the same, averaged over the episode's steps).
#pragma once

#include "scenarios/scenario.h"

namespace infobot::particles {

scenarios::ParamTable ReferenceTable();
scenarios::ScenarioPtr MakeReference(const scenarios::Params& p, const std::string& path);

}  // namespace infobot::particles
