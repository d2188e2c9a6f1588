// particles/common.h — what the particle scenarios share: the physics parameters (MPE's defaults),
// the movement action mapping, the message channel, colours, shapes and the drawing helpers.
//
// Movement: Discrete(5) as MPE's one-hot movement input (environment.py, _set_action):
//   0 none, 1 +x, 2 -x, 3 +y, 4 -y; or Box(2) in [-1, 1] (clipped). The force is the action times
//   `accel` (MPE's sensitivity, 5).
// Messages: an agent's utterance at step t is its communication state c (MPE's update_agent_state)
// and appears in the other agents' observations after that step. A listener reads one one-hot
// block of `vocab_size` per other agent, in agent order skipping itself; a silent speaker, or a
// message withheld by the delivery mask (EnvIO::delivery[listener * N + speaker] == 0), reads as
// zeros. `message_channel` puts these blocks on the goal channel (the bottleneck's side
// information, the default) or at the end of the observation (MPE's exact vector).
#pragma once

#include <cstdint>
#include <string>

#include "particles/world.h"
#include "render/canvas.h"
#include "scenarios/params.h"
#include "scenarios/scenario.h"

namespace infobot::particles {

// "contacts", "solid_landmarks", "walls", "dt", "damping", "accel", "max_speed".
void AddPhysicsParams(scenarios::ParamTable& t, const std::string& contacts_default);
WorldDef PhysicsDef(const scenarios::Params& p);
// Cross-parameter rules (ConfigError under `path`): walls, when on, enclose the spawn square
// [-1, 1]^2 with room for the largest body; with Box2D contacts the fastest possible speed must
// stay under Box2D's cap of 2 length units of translation per step.
void ValidatePhysics(const scenarios::Params& p, const std::string& path, float largest_size);

inline void DiscreteMove(int32_t a, float accel, float* force) {
  static constexpr float kX[5] = {0.f, 1.f, -1.f, 0.f, 0.f};
  static constexpr float kY[5] = {0.f, 0.f, 0.f, 1.f, -1.f};
  force[0] = kX[a] * accel;
  force[1] = kY[a] * accel;
}
inline float Clip1(float v) { return v < -1.f ? -1.f : (v > 1.f ? 1.f : v); }
inline void ContinuousMove(const float* a, float accel, float* force) {
  force[0] = Clip1(a[0]) * accel;
  force[1] = Clip1(a[1]) * accel;
}

// said[k]: agent k's last symbol, or -1 when silent. Writes (n - 1) * vocab floats.
void WriteMessages(const int32_t* said, int n, int listener, int vocab, const uint8_t* delivery, float* out);
inline bool Delivered(const uint8_t* delivery, int n, int listener, int speaker) {
  return delivery == nullptr || delivery[listener * n + speaker] != 0;
}

// Positions and velocities of every body (checkpoints); LoadWorld also syncs Box2D.
void SaveWorld(const World& w, scenarios::StateWriter& out);
void LoadWorld(World& w, scenarios::StateReader& in);

// Mordatch colours and shapes (ids index these tables).
constexpr int kMaxColours = 3;
constexpr int kMaxShapes = 3;
const char* ColourName(int c);  // "red", "green", "blue"
const char* ShapeName(int s);   // "circle", "square", "triangle"
render::Rgb ColourRgb(int c);
// Utterance symbols as letters: A..Z, a..z, 0..9, '+', '-' (vocabularies up to 64).
char SymbolChar(int symbol);

// Drawing: the default view is MPE's camera ([-1, 1] around the origin, a little margin).
void BeginFrame(render::Canvas& c, float walls);
void DrawLandmark(render::Canvas& c, float x, float y, float size, Shape shape, render::Rgb colour);
void DrawAgent(render::Canvas& c, float x, float y, float size, render::Rgb colour, const std::string& label);
// A speech bubble with the symbol above an agent; `delivered` = false draws it struck through.
void DrawUtterance(render::Canvas& c, float x, float y, float size, int symbol, bool delivered);

}  // namespace infobot::particles
