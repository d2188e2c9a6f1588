// particles/common.cpp — see common.h.
#include "particles/common.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.h"

namespace infobot::particles {

using scenarios::ParamTable;
using scenarios::Params;

void AddPhysicsParams(ParamTable& t, const std::string& contacts_default) {
  t.Choice("contacts", contacts_default, {"box2d", "soft", "none"},
           "rigid Box2D contacts, MPE's soft contact force, or none (bodies pass through)")
      .Bool("solid_landmarks", false, "landmarks are obstacles (contacts box2d/soft); off: agents can stand on them")
      .Float("walls", 0.0, 0.0, 100.0, "half-extent of square boundary walls; 0 = no walls (as MPE)")
      .Float("dt", 0.1, 1e-4, 1.0, "time step (MPE 0.1)")
      .Float("damping", 0.25, 0.0, 0.99, "velocity damping per step (MPE 0.25)")
      .Float("accel", 5.0, 0.0, 100.0, "force per unit action (MPE's sensitivity 5)")
      .Float("max_speed", 0.0, 0.0, 100.0, "speed limit; 0 = none (MPE's None)");
}

WorldDef PhysicsDef(const Params& p) {
  WorldDef d;
  const std::string& c = p.Str("contacts");
  d.contacts = c == "box2d" ? Contacts::kBox2D : (c == "soft" ? Contacts::kSoft : Contacts::kNone);
  d.walls = static_cast<float>(p.Float("walls"));
  d.dt = static_cast<float>(p.Float("dt"));
  d.damping = static_cast<float>(p.Float("damping"));
  d.max_speed = static_cast<float>(p.Float("max_speed"));
  return d;
}

void ValidatePhysics(const Params& p, const std::string& path, float largest_size) {
  const double walls = p.Float("walls");
  if (walls > 0.0 && walls < 1.0 + largest_size)
    throw ConfigError(JoinPath(path, "walls"), "must be 0 (no walls) or at least " + std::to_string(1.0 + largest_size) +
                                                   " (bodies spawn in [-1, 1]^2), got " + std::to_string(walls));
  if (p.Str("contacts") != "box2d") return;
  const WorldDef d;
  const double damping = p.Float("damping"), dt = p.Float("dt"), max_speed = p.Float("max_speed");
  // Terminal speed of a unit action: accel * dt / damping (v = v (1 - d) + a dt).
  double top = damping > 0.0 ? p.Float("accel") * dt / damping : 1e300;
  if (max_speed > 0.0) top = std::min(top, max_speed);
  const double cap = 2.0 / (d.box2d_scale * dt);  // b2_maxTranslation = 2 per step
  if (top > cap)
    throw ConfigError(JoinPath(path, "max_speed"),
                      "with contacts \"box2d\" the top speed (" + (top > 1e299 ? std::string("unbounded") : std::to_string(top)) +
                          ") must stay under " + std::to_string(cap) +
                          " (Box2D moves a body at most 2 units per step at scale " + std::to_string(d.box2d_scale) +
                          "); set max_speed <= " + std::to_string(cap) + " or lower accel");
}

void WriteMessages(const int32_t* said, int n, int listener, int vocab, const uint8_t* delivery, float* out) {
  for (int k = 0; k < n; ++k) {
    if (k == listener) continue;
    std::memset(out, 0, sizeof(float) * vocab);
    if (said[k] >= 0 && Delivered(delivery, n, listener, k)) out[said[k]] = 1.f;
    out += vocab;
  }
}

void SaveWorld(const World& w, scenarios::StateWriter& out) {
  for (int i = 0; i < 2 * w.num_bodies(); ++i) {
    out.Put(w.pos()[i]);
    out.Put(w.vel()[i]);
  }
}

void LoadWorld(World& w, scenarios::StateReader& in) {
  for (int i = 0; i < w.num_bodies(); ++i) {
    float v[4];
    for (int k = 0; k < 2; ++k) {  // far beyond any arena, but keeps Box2D's arithmetic finite
      v[k] = in.GetFinite("particle position", 1e6f);
      v[2 + k] = in.GetFinite("particle velocity", 1e6f);
    }
    w.Set(i, v[0], v[1], v[2], v[3]);
  }
  w.Sync();
}

const char* ColourName(int c) {
  static const char* kNames[kMaxColours] = {"red", "green", "blue"};
  INFOBOT_CHECK(c >= 0 && c < kMaxColours);
  return kNames[c];
}
const char* ShapeName(int s) {
  static const char* kNames[kMaxShapes] = {"circle", "square", "triangle"};
  INFOBOT_CHECK(s >= 0 && s < kMaxShapes);
  return kNames[s];
}
render::Rgb ColourRgb(int c) {
  static const render::Rgb kRgb[kMaxColours] = {{0.85, 0.22, 0.22}, {0.2, 0.68, 0.3}, {0.22, 0.4, 0.88}};
  INFOBOT_CHECK(c >= 0 && c < kMaxColours);
  return kRgb[c];
}
char SymbolChar(int symbol) {
  static const char kChars[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+-";
  INFOBOT_CHECK(symbol >= 0 && symbol < 64);
  return kChars[symbol];
}

void BeginFrame(render::Canvas& c, float walls) {
  const double e = walls > 0.f ? walls + 0.1 : 1.25;
  c.SetView(-e, -e, e, e);
  c.Clear({1, 1, 1});
  if (walls > 0.f) {
    const render::Rgb grey{0.3, 0.3, 0.3};
    c.Line(-walls, -walls, walls, -walls, grey, 2);
    c.Line(walls, -walls, walls, walls, grey, 2);
    c.Line(walls, walls, -walls, walls, grey, 2);
    c.Line(-walls, walls, -walls, -walls, grey, 2);
  } else {
    c.Rect(-1, -1, 1, 1, {0.96, 0.96, 0.96});  // MPE's spawn square
  }
}

void DrawLandmark(render::Canvas& c, float x, float y, float size, Shape shape, render::Rgb colour) {
  switch (shape) {
    case Shape::kCircle:
      c.Circle(x, y, size, colour);
      break;
    case Shape::kSquare:
      c.Rect(x - size, y - size, x + size, y + size, colour);
      break;
    case Shape::kTriangle: {
      const double h = std::sqrt(3.0) * size;
      const double xy[6] = {x, y + 2.0 * size, x - h, y - size, x + h, y - size};
      c.Polygon(xy, 3, colour);
      break;
    }
  }
}

void DrawAgent(render::Canvas& c, float x, float y, float size, render::Rgb colour, const std::string& label) {
  c.Circle(x, y, size, colour, 0.85);
  c.CircleOutline(x, y, size, {0.1, 0.1, 0.1}, 1.5);
  if (!label.empty()) c.Text(x, y, label, std::max(9.0, 1.1 * size * c.scale()), {1, 1, 1});
}

void DrawUtterance(render::Canvas& c, float x, float y, float size, int symbol, bool delivered) {
  const double bx = x + 1.6 * size, by = y + 1.8 * size, r = 1.1 * size;
  c.Circle(bx, by, r, {1.0, 0.97, 0.75});
  c.CircleOutline(bx, by, r, {0.4, 0.4, 0.2}, 1.0);
  c.Text(bx, by, std::string(1, SymbolChar(symbol)), std::max(9.0, 1.3 * r * c.scale()), {0.15, 0.15, 0.1});
  if (!delivered) c.Line(bx - r, by - r, bx + r, by + r, {0.8, 0.1, 0.1}, 2.0);
}

}  // namespace infobot::particles
