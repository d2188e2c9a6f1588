// particles/world.h — the particle world's physics: point-mass agents and landmarks in the plane,
// integrated exactly as OpenAI's multiagent-particle-envs (MPE, multiagent/core.py) and, for rigid
// contacts, stepped by Box2D 2.4.
//
// The MPE update, per step of dt for every movable body with force F (action x accel):
//     v <- v * (1 - damping) + F / m * dt        (then clamped to max_speed when one is set)
//     p <- p + v * dt
// With the defaults (dt 0.1, damping 0.25, mass 1, accel 5) a constant unit action gives speeds
// 0.5, 0.875, ... -> 2.0 (tests/particles/world_test.cpp pins it).
//
// Contacts (WorldDef::contacts):
//   kNone    bodies pass through each other; the update above only (simple_reference's case: none
//            of its entities collide). No Box2D object is built: the contact-free fast path.
//   kSoft    MPE's soft contact force between every pair of colliding bodies, all treated as
//            circles of radius `size`: penetration = k * log(1 + exp(-(dist - r_a - r_b) / k)),
//            force = contact_force * penetration along the centre line (k = contact_margin); added
//            to F before the update. For exact comparisons with MPE runs that enable collisions.
//   kBox2D   rigid, non-penetrating contacts solved by Box2D (agents are dynamic circles, solid
//            landmarks static circles, squares or triangles). Each step we compute the MPE velocity
//            ourselves (damping, force, max_speed clamp), hand it to Box2D with SetLinearVelocity,
//            and let b2World::Step integrate the position and resolve contacts (Box2D's own damping
//            is zero, sleeping off, warm starting off, friction and restitution zero). A body that
//            touches nothing therefore moves exactly as in MPE (to float rounding); REFERENCE.md's
//            equivalent alternative (Box2D damping c = d / (h (1 - d)) with forces scaled by
//            1 / (1 - d)) cannot express the max_speed clamp, which is why we set velocities.
//
// Scale: MPE's entities have radius 0.05 in a [-1, 1] world, below Box2D's tuned range (0.1 to 10
// length units), so Box2D sees the world multiplied by `box2d_scale` (default 4: agents of radius
// 0.2 m in an 8 m arena; the terminal speed 2.0 moves 0.8 m per step, under b2_maxTranslation's
// 2 m). A power of two, so converting between the two units is exact in float and a state saved
// in world units restores Box2D's bodies bit for bit.
//
// Shapes: `size` is the radius of the shape's inscribed circle: a circle of radius s, a square of
// side 2s, an equilateral triangle of circumradius 2s (pointing up). Soft contacts and MPE treat
// every body as a circle of radius s.
//
// Walls (WorldDef::walls > 0): a square boundary at +-walls. With Box2D they are static edges; with
// kNone / kSoft a body is clamped inside and loses the velocity component into the wall (MPE has no
// walls; this is our addition and is off by default).
//
// Each World owns its own b2World: nothing is shared between instances. Step() allocates nothing
// once the world has seen its densest contact configuration, which the constructor provokes
// up front (every body at the origin for one step) so that Box2D's block allocator and pair buffer
// reach their final size before the first episode.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

class b2World;
class b2Body;

namespace infobot::particles {

enum class Contacts { kNone, kSoft, kBox2D };
enum class Shape { kCircle = 0, kSquare = 1, kTriangle = 2 };

// World constants; the defaults are MPE's (REFERENCE.md section 2).
struct WorldDef {
  float dt = 0.1f;
  float damping = 0.25f;
  float max_speed = 0.f;         // <= 0: no limit (MPE's None)
  float contact_force = 100.f;   // kSoft
  float contact_margin = 1e-3f;  // kSoft
  Contacts contacts = Contacts::kBox2D;
  float walls = 0.f;             // half-extent of the boundary; 0: no walls
  float box2d_scale = 4.f;       // Box2D length units per world unit (a power of two)
  int velocity_iterations = 8;   // Box2D solver iterations (its usual values)
  int position_iterations = 3;
};

struct BodyDef {
  float size = 0.05f;  // inscribed radius
  float mass = 1.f;
  Shape shape = Shape::kCircle;
  bool movable = true;  // agents: true; landmarks: false
  bool collide = true;  // takes part in contacts (kSoft, kBox2D)
};

class World {
 public:
  World(const WorldDef& def, std::vector<BodyDef> bodies);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const WorldDef& def() const { return def_; }
  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  const BodyDef& body(int i) const { return bodies_[i]; }

  // State, in world units: position and velocity of body i are pos()[2i], pos()[2i+1], ...
  const float* pos() const { return pos_.data(); }
  const float* vel() const { return vel_.data(); }
  // Sets body i's state (velocity ignored for static bodies). Call Sync() after a batch of sets
  // (a reset) so the Box2D bodies follow.
  void Set(int i, float x, float y, float vx = 0.f, float vy = 0.f);
  void Sync();

  // One step of dt. force[2i], force[2i+1] is the force on body i (ignored for static bodies);
  // nullptr means no forces.
  void Step(const float* force);

  // The Box2D world (nullptr unless contacts == kBox2D), for the benchmark's bare-step baseline.
  b2World* box2d() { return b2_.get(); }

 private:
  void BuildBox2D();
  void SoftForces(float* force) const;
  void ClampToWalls(int i);

  WorldDef def_;
  std::vector<BodyDef> bodies_;
  std::vector<float> pos_, vel_;
  std::vector<float> scratch_force_;
  std::unique_ptr<b2World> b2_;
  std::vector<b2Body*> b2_bodies_;  // nullptr for bodies not in Box2D (non-colliding ones)
};

}  // namespace infobot::particles
