// particles/world.cpp — see world.h.
#include "particles/world.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace infobot::particles {

World::World(const WorldDef& def, std::vector<BodyDef> bodies)
    : def_(def), bodies_(std::move(bodies)), pos_(2 * bodies_.size(), 0.f), vel_(2 * bodies_.size(), 0.f),
      scratch_force_(2 * bodies_.size(), 0.f) {
  INFOBOT_CHECK(def_.dt > 0.f);
  INFOBOT_CHECK(def_.damping >= 0.f && def_.damping < 1.f);
  INFOBOT_CHECK(def_.box2d_scale > 0.f);
  for (const BodyDef& b : bodies_) INFOBOT_CHECK(b.size > 0.f && b.mass > 0.f);
  if (def_.contacts == Contacts::kBox2D) BuildBox2D();
}

World::~World() = default;

void World::BuildBox2D() {
  const float s = def_.box2d_scale;
  b2_ = std::make_unique<b2World>(b2Vec2(0.f, 0.f));
  b2_->SetAllowSleeping(false);
  // Off so that a body's state is its position and velocity alone: a world rebuilt from saved
  // positions continues the same trajectory (no cached impulses to lose).
  b2_->SetWarmStarting(false);
  b2_bodies_.assign(bodies_.size(), nullptr);
  for (size_t i = 0; i < bodies_.size(); ++i) {
    const BodyDef& b = bodies_[i];
    if (!b.collide) continue;
    b2BodyDef bd;
    bd.type = b.movable ? b2_dynamicBody : b2_staticBody;
    bd.fixedRotation = true;
    bd.allowSleep = false;
    bd.linearDamping = 0.f;
    // An agent crosses 0.2 world units a step at top speed, four times its radius: without
    // continuous collision between dynamic bodies, two agents heading at each other would tunnel.
    bd.bullet = b.movable;
    b2Body* body = b2_->CreateBody(&bd);
    const float r = b.size * s;
    b2FixtureDef fd;
    fd.friction = 0.f;
    fd.restitution = 0.f;
    b2CircleShape circle;
    b2PolygonShape poly;
    float area = 0.f;
    if (b.shape == Shape::kCircle || b.movable) {
      circle.m_radius = r;
      fd.shape = &circle;
      area = b2_pi * r * r;
    } else if (b.shape == Shape::kSquare) {
      poly.SetAsBox(r, r);
      fd.shape = &poly;
      area = 4.f * r * r;
    } else {  // equilateral triangle with inradius r (circumradius 2r), pointing up
      const float h = std::sqrt(3.f) * r;
      b2Vec2 v[3] = {b2Vec2(0.f, 2.f * r), b2Vec2(-h, -r), b2Vec2(h, -r)};
      poly.Set(v, 3);
      fd.shape = &poly;
      area = 3.f * std::sqrt(3.f) * r * r;
    }
    fd.density = b.mass / area;
    body->CreateFixture(&fd);
    b2_bodies_[i] = body;
  }
  if (def_.walls > 0.f) {
    b2BodyDef bd;
    b2Body* walls = b2_->CreateBody(&bd);
    const float w = def_.walls * s;
    const b2Vec2 c[4] = {b2Vec2(-w, -w), b2Vec2(w, -w), b2Vec2(w, w), b2Vec2(-w, w)};
    for (int k = 0; k < 4; ++k) {
      b2EdgeShape e;
      e.SetTwoSided(c[k], c[(k + 1) % 4]);
      b2FixtureDef fd;
      fd.shape = &e;
      fd.friction = 0.f;
      walls->CreateFixture(&fd);
    }
  }
  // Warm-up: the densest contact configurations (everything at the origin; every movable body in a
  // corner, touching two walls) grow Box2D's contact pool and pair buffer to their final size now,
  // so Step() never allocates later.
  for (int phase = 0; phase < (def_.walls > 0.f ? 2 : 1); ++phase) {
    for (size_t i = 0; i < bodies_.size(); ++i) {
      if (!b2_bodies_[i]) continue;
      const float at = phase == 0 || !bodies_[i].movable ? 0.f : (def_.walls - bodies_[i].size) * s;
      b2_bodies_[i]->SetTransform(b2Vec2(at, at), 0.f);
      b2_bodies_[i]->SetLinearVelocity(b2Vec2(0.f, 0.f));
    }
    b2_->Step(def_.dt, def_.velocity_iterations, def_.position_iterations);
  }
  Sync();
}

void World::Set(int i, float x, float y, float vx, float vy) {
  pos_[2 * i] = x;
  pos_[2 * i + 1] = y;
  vel_[2 * i] = bodies_[i].movable ? vx : 0.f;
  vel_[2 * i + 1] = bodies_[i].movable ? vy : 0.f;
}

void World::Sync() {
  if (!b2_) return;
  const float s = def_.box2d_scale;
  for (size_t i = 0; i < bodies_.size(); ++i) {
    if (!b2_bodies_[i]) continue;
    b2_bodies_[i]->SetTransform(b2Vec2(pos_[2 * i] * s, pos_[2 * i + 1] * s), 0.f);
    b2_bodies_[i]->SetLinearVelocity(b2Vec2(vel_[2 * i] * s, vel_[2 * i + 1] * s));
  }
}

// MPE's get_collision_force for every colliding pair; forces on movable bodies only. Coincident
// centres (where MPE divides by zero) give no force.
void World::SoftForces(float* force) const {
  const int n = num_bodies();
  const float k = def_.contact_margin;
  for (int a = 0; a < n; ++a) {
    if (!bodies_[a].collide) continue;
    for (int b = a + 1; b < n; ++b) {
      if (!bodies_[b].collide || (!bodies_[a].movable && !bodies_[b].movable)) continue;
      const float dx = pos_[2 * a] - pos_[2 * b], dy = pos_[2 * a + 1] - pos_[2 * b + 1];
      const float dist = std::sqrt(dx * dx + dy * dy);
      if (dist <= 0.f) continue;
      const float x = -(dist - bodies_[a].size - bodies_[b].size) / k;
      const float penetration = (x > 30.f ? x : std::log1p(std::exp(x))) * k;  // logaddexp(0, x) * k
      const float f = def_.contact_force * penetration / dist;
      if (bodies_[a].movable) {
        force[2 * a] += f * dx;
        force[2 * a + 1] += f * dy;
      }
      if (bodies_[b].movable) {
        force[2 * b] -= f * dx;
        force[2 * b + 1] -= f * dy;
      }
    }
  }
}

void World::ClampToWalls(int i) {
  const float lim = def_.walls - bodies_[i].size;
  for (int d = 0; d < 2; ++d) {
    float& p = pos_[2 * i + d];
    float& v = vel_[2 * i + d];
    if (p > lim) {
      p = lim;
      if (v > 0.f) v = 0.f;
    } else if (p < -lim) {
      p = -lim;
      if (v < 0.f) v = 0.f;
    }
  }
}

void World::Step(const float* force) {
  const int n = num_bodies();
  const float* f = force;
  if (def_.contacts == Contacts::kSoft) {
    if (force)
      std::copy(force, force + 2 * n, scratch_force_.begin());
    else
      std::fill(scratch_force_.begin(), scratch_force_.end(), 0.f);
    SoftForces(scratch_force_.data());
    f = scratch_force_.data();
  }
  const float keep = 1.f - def_.damping, dt = def_.dt, s = def_.box2d_scale;
  for (int i = 0; i < n; ++i) {
    const BodyDef& b = bodies_[i];
    if (!b.movable) continue;
    float vx = vel_[2 * i] * keep, vy = vel_[2 * i + 1] * keep;
    if (f) {
      vx += f[2 * i] / b.mass * dt;
      vy += f[2 * i + 1] / b.mass * dt;
    }
    if (def_.max_speed > 0.f) {
      const float speed = std::sqrt(vx * vx + vy * vy);
      if (speed > def_.max_speed) {
        vx = vx / speed * def_.max_speed;
        vy = vy / speed * def_.max_speed;
      }
    }
    vel_[2 * i] = vx;
    vel_[2 * i + 1] = vy;
    if (b2_ && b2_bodies_[i]) {
      b2_bodies_[i]->SetLinearVelocity(b2Vec2(vx * s, vy * s));
    } else {
      pos_[2 * i] += vx * dt;
      pos_[2 * i + 1] += vy * dt;
      if (def_.walls > 0.f) ClampToWalls(i);
    }
  }
  if (!b2_) return;
  b2_->Step(dt, def_.velocity_iterations, def_.position_iterations);
  const float inv = 1.f / s;
  for (int i = 0; i < n; ++i) {
    if (!bodies_[i].movable || !b2_bodies_[i]) continue;
    const b2Vec2& p = b2_bodies_[i]->GetPosition();
    const b2Vec2& v = b2_bodies_[i]->GetLinearVelocity();
    pos_[2 * i] = p.x * inv;
    pos_[2 * i + 1] = p.y * inv;
    vel_[2 * i] = v.x * inv;
    vel_[2 * i + 1] = v.y * inv;
  }
}

}  // namespace infobot::particles
