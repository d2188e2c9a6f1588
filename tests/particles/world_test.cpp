// tests/particles/world_test.cpp — the physics rules of particles/world.h: MPE's integration
// (speed sequence, 25-step positions against a double-precision transcription of MPE's update),
// the soft contact force, Box2D's rigid contacts, shapes, walls, and the determinism hash.
#include <catch2/catch.hpp>
#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "particles/world.h"
#include "core/rng.h"

using namespace infobot;
using namespace infobot::particles;

namespace {

const Contacts kAllModes[] = {Contacts::kNone, Contacts::kSoft, Contacts::kBox2D};

WorldDef Def(Contacts c) {
  WorldDef d;
  d.contacts = c;
  return d;
}

// MPE's integrate_state (core.py) in double precision, for free bodies.
struct MpeBody {
  double x, y, vx, vy;
};
void MpeStep(std::vector<MpeBody>& b, const std::vector<double>& force, double max_speed) {
  for (size_t i = 0; i < b.size(); ++i) {
    b[i].vx = b[i].vx * (1 - 0.25) + force[2 * i] / 1.0 * 0.1;
    b[i].vy = b[i].vy * (1 - 0.25) + force[2 * i + 1] / 1.0 * 0.1;
    if (max_speed > 0) {
      const double s = std::sqrt(b[i].vx * b[i].vx + b[i].vy * b[i].vy);
      if (s > max_speed) {
        b[i].vx = b[i].vx / s * max_speed;
        b[i].vy = b[i].vy / s * max_speed;
      }
    }
    b[i].x += b[i].vx * 0.1;
    b[i].y += b[i].vy * 0.1;
  }
}

}  // namespace

TEST_CASE("particles world: a constant unit action from rest gives speeds 0.5, 0.875, ... -> 2.0", "[particles]") {
  for (Contacts mode : kAllModes) {
    INFO("contacts mode " << static_cast<int>(mode));
    World w(Def(mode), {BodyDef{}});
    w.Set(0, 0.f, 0.f);
    w.Sync();
    const float force[2] = {5.f, 0.f};  // unit action x accel 5
    double expected = 0.0;
    for (int t = 1; t <= 60; ++t) {
      w.Step(force);
      expected = expected * 0.75 + 0.5;
      REQUIRE(w.vel()[0] == Approx(expected).margin(1e-5));
      REQUIRE(w.vel()[1] == Approx(0.0).margin(1e-6));
      if (t == 1) REQUIRE(w.vel()[0] == Approx(0.5).margin(1e-6));
      if (t == 2) REQUIRE(w.vel()[0] == Approx(0.875).margin(1e-6));
    }
    CHECK(w.vel()[0] == Approx(2.0).margin(1e-5));
  }
}

TEST_CASE("particles world: 25 collision-free steps match MPE's update within 1e-5", "[particles]") {
  for (Contacts mode : kAllModes) {
    for (double max_speed : {0.0, 0.7}) {
      INFO("contacts mode " << static_cast<int>(mode) << ", max_speed " << max_speed);
      WorldDef d = Def(mode);
      d.max_speed = static_cast<float>(max_speed);
      // Three agents far apart (they never meet within 25 steps at speed <= 2) and a landmark.
      std::vector<BodyDef> bodies(3);
      bodies.push_back(BodyDef{0.05f, 1.f, Shape::kSquare, false, true});
      World w(d, bodies);
      std::vector<MpeBody> ref = {{-6, 0, 0.3, -0.2}, {0, 6, 0, 0}, {6, -6, -1, 1}};
      for (int i = 0; i < 3; ++i)
        w.Set(i, static_cast<float>(ref[i].x), static_cast<float>(ref[i].y), static_cast<float>(ref[i].vx),
              static_cast<float>(ref[i].vy));
      w.Set(3, 20.f, 20.f);
      w.Sync();
      Rng rng(7);
      for (int t = 0; t < 25; ++t) {
        std::vector<float> f(8, 0.f);
        std::vector<double> fd(6, 0.0);
        for (int k = 0; k < 6; ++k) {
          f[k] = static_cast<float>(rng.Uniform(-5.0, 5.0));
          fd[k] = f[k];
        }
        w.Step(f.data());
        MpeStep(ref, fd, max_speed);
      }
      for (int i = 0; i < 3; ++i) {
        CHECK(w.pos()[2 * i] == Approx(ref[i].x).margin(1e-5));
        CHECK(w.pos()[2 * i + 1] == Approx(ref[i].y).margin(1e-5));
        CHECK(w.vel()[2 * i] == Approx(ref[i].vx).margin(1e-5));
        CHECK(w.vel()[2 * i + 1] == Approx(ref[i].vy).margin(1e-5));
      }
      CHECK(w.pos()[6] == 20.f);  // static bodies never move
    }
  }
}

TEST_CASE("particles world: soft contacts apply MPE's force formula", "[particles]") {
  WorldDef d = Def(Contacts::kSoft);
  World w(d, {BodyDef{}, BodyDef{}});
  // Overlapping by 0.02 along x (radii 0.05 + 0.05, centres 0.08 apart).
  w.Set(0, 0.f, 0.f);
  w.Set(1, 0.08f, 0.f);
  w.Step(nullptr);
  const double k = 1e-3, dist = 0.08, pen = std::log1p(std::exp(-(dist - 0.1) / k)) * k;
  const double f = 100.0 * pen;  // along the centre line, pushing apart
  CHECK(w.vel()[0] == Approx(-f * 0.1).epsilon(1e-4));
  CHECK(w.vel()[2] == Approx(f * 0.1).epsilon(1e-4));
  CHECK(w.vel()[1] == 0.f);
  // Far apart: the force is negligible (exp underflows), as in MPE.
  World far(d, {BodyDef{}, BodyDef{}});
  far.Set(0, 0.f, 0.f);
  far.Set(1, 1.f, 0.f);
  far.Step(nullptr);
  CHECK(far.vel()[0] == 0.f);
  // A non-colliding body feels nothing.
  World ghost(d, {BodyDef{}, BodyDef{0.05f, 1.f, Shape::kCircle, true, false}});
  ghost.Set(0, 0.f, 0.f);
  ghost.Set(1, 0.05f, 0.f);
  ghost.Step(nullptr);
  CHECK(ghost.vel()[0] == 0.f);
}

TEST_CASE("particles world: Box2D contacts are rigid; contacts none pass through", "[particles]") {
  for (Contacts mode : {Contacts::kBox2D, Contacts::kNone}) {
    World w(Def(mode), {BodyDef{}, BodyDef{}});
    w.Set(0, -0.5f, 0.f);
    w.Set(1, 0.5f, 0.f);
    w.Sync();
    const float force[4] = {5.f, 0.f, -5.f, 0.f};  // head-on
    float min_gap = 1e9f;
    for (int t = 0; t < 40; ++t) {
      w.Step(force);
      min_gap = std::min(min_gap, std::fabs(w.pos()[2] - w.pos()[0]) - 0.1f);
    }
    if (mode == Contacts::kBox2D) {
      CHECK(min_gap > -0.01f);                     // never more than Box2D's slop inside each other
      CHECK(w.pos()[0] < w.pos()[2]);              // still in order: they did not pass
      CHECK(std::fabs(w.pos()[1]) < 1e-4f);        // a head-on push stays on the line
    } else {
      CHECK(w.pos()[0] > w.pos()[2]);  // passed through each other
    }
  }
}

TEST_CASE("particles world: solid landmarks stop agents at their faces, by shape", "[particles]") {
  for (Shape shape : {Shape::kCircle, Shape::kSquare, Shape::kTriangle}) {
    INFO("shape " << static_cast<int>(shape));
    World w(Def(Contacts::kBox2D), {BodyDef{}, BodyDef{0.1f, 1.f, shape, false, true}});
    w.Set(0, -0.6f, 0.f);
    w.Set(1, 0.f, 0.f);
    w.Sync();
    const float force[4] = {5.f, 0.f, 0.f, 0.f};
    for (int t = 0; t < 40; ++t) w.Step(force);
    if (shape == Shape::kTriangle) {
      // The triangle's left edge is slanted: a frictionless agent pushed along +x slides up it.
      CHECK(w.pos()[1] > 0.05f);
    } else {
      // Circle and square present a face at x = -0.1 (inscribed radius 0.1): the agent stops there.
      CHECK(w.pos()[0] == Approx(-0.15f).margin(0.01f));
      CHECK(std::fabs(w.pos()[1]) < 1e-4f);
    }
    CHECK(w.pos()[2] == 0.f);  // the landmark did not move
  }
  // A non-solid landmark is walked over.
  World w(Def(Contacts::kBox2D), {BodyDef{}, BodyDef{0.1f, 1.f, Shape::kSquare, false, false}});
  w.Set(0, -0.6f, 0.f);
  w.Sync();
  const float force[4] = {5.f, 0.f, 0.f, 0.f};
  for (int t = 0; t < 20; ++t) w.Step(force);
  CHECK(w.pos()[0] > 0.5f);
}

TEST_CASE("particles world: walls keep bodies inside in every contact mode", "[particles]") {
  for (Contacts mode : kAllModes) {
    INFO("contacts mode " << static_cast<int>(mode));
    WorldDef d = Def(mode);
    d.walls = 1.2f;
    World w(d, {BodyDef{}});
    w.Set(0, 0.f, 0.f);
    w.Sync();
    const float force[2] = {5.f, 5.f};
    for (int t = 0; t < 50; ++t) {
      w.Step(force);
      REQUIRE(w.pos()[0] <= 1.2f - 0.05f + 0.01f);
      REQUIRE(w.pos()[1] <= 1.2f - 0.05f + 0.01f);
    }
    CHECK(w.pos()[0] > 1.1f);  // pressed into the corner
  }
}

TEST_CASE("particles world: Box2D stepping is deterministic (hash of a crowded rollout)", "[particles]") {
  auto run = [](uint64_t seed) {
    WorldDef d = Def(Contacts::kBox2D);
    d.walls = 1.1f;
    std::vector<BodyDef> bodies(6);
    for (int l = 0; l < 3; ++l) bodies.push_back(BodyDef{0.08f, 1.f, static_cast<Shape>(l), false, true});
    World w(d, bodies);
    Rng rng(seed);
    for (int i = 0; i < 9; ++i)
      w.Set(i, static_cast<float>(rng.Uniform(-0.5, 0.5)), static_cast<float>(rng.Uniform(-0.5, 0.5)));
    w.Sync();
    uint64_t h = 1469598103934665603ull;
    std::vector<float> f(18, 0.f);
    for (int t = 0; t < 300; ++t) {
      for (int k = 0; k < 12; ++k) f[k] = static_cast<float>(rng.Uniform(-5.0, 5.0));
      w.Step(f.data());
      for (int k = 0; k < 18; ++k) {
        uint32_t bits;
        std::memcpy(&bits, &w.pos()[k], 4);
        h = (h ^ bits) * 1099511628211ull;
      }
    }
    return h;
  };
  const uint64_t a = run(3);
  CHECK(a == run(3));
  CHECK(a != run(4));
}

TEST_CASE("particles world: instances are isolated (interleaved stepping changes nothing)", "[particles]") {
  auto make = [] {
    auto w = std::make_unique<World>(Def(Contacts::kBox2D), std::vector<BodyDef>(3));
    w->Set(0, -0.2f, 0.f);
    w->Set(1, 0.2f, 0.f);
    w->Set(2, 0.f, 0.15f);
    w->Sync();
    return w;
  };
  auto a = make(), b = make(), c = make();
  const float f1[6] = {5, 0, -5, 0, 0, -5}, f2[6] = {-5, 5, 5, 5, 5, 0};
  for (int t = 0; t < 30; ++t) {
    a->Step(f1);
    c->Step(f2);  // a different world stepped in between
    b->Step(f1);
  }
  for (int k = 0; k < 6; ++k) CHECK(a->pos()[k] == b->pos()[k]);
}
