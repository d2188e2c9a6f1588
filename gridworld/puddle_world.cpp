// gridworld/puddle_world.cpp — see puddle_world.h.
#include "gridworld/puddle_world.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace infobot::gridworld::puddle {

namespace {

const char* const kObjectNames[kObjects] = {"triangle", "star", "diamond", "circle", "heart",
                                            "spade",    "rock", "tree",    "horse",  "house"};
const char* const kExtremes[4] = {"northernmost", "southernmost", "westernmost", "easternmost"};

// Carves rows [top, bottom] x columns [left, right] (clamped to the map) to grass.
void Carve(Map* m, int top, int bottom, int left, int right) {
  top = std::max(top, 0), left = std::max(left, 0);
  bottom = std::min(bottom, m->size - 1), right = std::min(right, m->size - 1);
  for (int y = top; y <= bottom; ++y)
    for (int x = left; x <= right; ++x) m->water[static_cast<size_t>(y * m->size + x)] = 0;
}

}  // namespace

void CarveWalk(const MapRules& rules, Rng& rng, Map* m) {
  const int n = rules.size;
  INFOBOT_CHECK(m->size == n && m->water.size() == static_cast<size_t>(n * n));
  std::fill(m->water.begin(), m->water.end(), uint8_t{1});
  int r = static_cast<int>(rng.Uniform() * n), c = static_cast<int>(rng.Uniform() * n);  // the walker (row, column)
  for (int i = 0; i < rules.carve_steps; ++i) {
    const int dir = static_cast<int>(rng.UniformInt(4));  // up, down, left, right
    const int w = rng.UniformRange(1, 2), len = rng.UniformRange(1, 7);
    const int lo = w / 2, hi = (w + 1) / 2;  // floor(w / 2), ceil(w / 2)
    switch (dir) {
      case 0: {  // up: rows r - len .. r, the walker to the top
        const int top = std::max(r - len, 0);
        Carve(m, top, r, std::max(c - lo, 0), std::min(c + hi, n));
        r = top;
        break;
      }
      case 1: {  // down
        const int bottom = std::min(r + len, n);
        Carve(m, r, bottom, std::max(c - lo, 0), std::min(c + hi, n));
        r = bottom;  // may be n, one past the map (as the reference's walker); the next stroke clamps
        break;
      }
      case 2: {  // left
        const int left = std::max(c - len, 0);
        Carve(m, std::max(r - lo, 0), std::min(r + hi, n), left, c);
        c = left;
        break;
      }
      default: {  // right
        const int right = std::min(c + len, n);
        Carve(m, std::max(r - lo, 0), std::min(r + hi, n), c, right);
        c = right;
        break;
      }
    }
  }
}

namespace {

// One map without the rejection rule: the random walk, then the objects. False when the grass is
// too small for them.
bool DrawOnce(const MapRules& rules, Rng& rng, Map* m) {
  const int n = rules.size;
  CarveWalk(rules, rng, m);
  std::fill(m->object.begin(), m->object.end(), int8_t{kNoObject});
  const int repeatables = rng.UniformRange(rules.repeatable_min, rules.repeatable_max);
  if (m->GrassCells() < kUnique + repeatables + 2) return false;
  auto place = [&](int object) {
    for (;;) {  // terminates: there are free grass cells left (checked above)
      const int cell = static_cast<int>(rng.UniformInt(static_cast<uint32_t>(n * n)));
      if (m->water[static_cast<size_t>(cell)] == 0 && m->object[static_cast<size_t>(cell)] == kNoObject) {
        m->object[static_cast<size_t>(cell)] = static_cast<int8_t>(object);
        return;
      }
    }
  };
  for (int u = 0; u < kUnique; ++u) place(u);
  for (int i = 0; i < repeatables; ++i) place(kUnique + static_cast<int>(rng.UniformInt(kRepeatable)));
  return true;
}

void Append(Instruction* in, const char* word) {
  const int id = WordId(word);
  INFOBOT_CHECK(id > 0 && in->length < kMaxLength);
  in->tokens[static_cast<size_t>(in->length++)] = static_cast<int8_t>(id);
}

void Words(Instruction* in, std::initializer_list<const char*> words) {
  for (const char* w : words) Append(in, w);
}

// "one above and two left", "two below", "one right" for a nonzero offset.
void OffsetWords(Instruction* in, int dy, int dx) {
  static const char* const kCount[3] = {"", "one", "two"};
  if (dy != 0) Words(in, {kCount[std::abs(dy)], dy < 0 ? "above" : "below"});
  if (dy != 0 && dx != 0) Append(in, "and");
  if (dx != 0) Words(in, {kCount[std::abs(dx)], dx < 0 ? "left" : "right"});
}

bool Usable(const Map& m, int x, int y) { return m.Inside(x, y) && !m.Water(x, y); }

void Push(Instruction in, Split split, std::vector<Instruction>* out) {
  if (split == Split::kAll || in.held_out() == (split == Split::kTest)) out->push_back(in);
}

void LocalInstructions(const Map& m, Split split, std::vector<Instruction>* out) {
  int ux[kUnique], uy[kUnique];
  for (int y = 0; y < m.size; ++y)
    for (int x = 0; x < m.size; ++x)
      if (m.Object(x, y) >= 0 && m.Object(x, y) < kUnique) ux[m.Object(x, y)] = x, uy[m.Object(x, y)] = y;
  for (int u = 0; u < kUnique; ++u)
    for (int k = 0; k < kLocalTemplates; ++k) {
      const int dy = k / 5 - 2, dx = k % 5 - 2, gx = ux[u] + dx, gy = uy[u] + dy;
      if (!Usable(m, gx, gy)) continue;
      Instruction in;
      in.kind = Kind::kLocal, in.template_id = k, in.object = u, in.goal_x = gx, in.goal_y = gy;
      Words(&in, {"go", "to", "the"});
      if (dy != 0 || dx != 0) {
        Append(&in, "cell");
        OffsetWords(&in, dy, dx);
        if (dx != 0) Append(&in, "of");  // "two above the heart", "one left of the heart"
        Append(&in, "the");
      }
      Append(&in, kObjectNames[u]);
      Push(in, split, out);
    }
}

void GlobalInstructions(const Map& m, Split split, std::vector<Instruction>* out) {
  for (int r = 0; r < kRepeatable; ++r) {
    const int object = kUnique + r;
    int count = 0;
    // Per extreme: its value, how many objects attain it, and where (the last one seen).
    int best[4] = {m.size, -1, m.size, -1}, ties[4] = {0, 0, 0, 0}, bx[4] = {0, 0, 0, 0}, by[4] = {0, 0, 0, 0};
    for (int y = 0; y < m.size; ++y)
      for (int x = 0; x < m.size; ++x) {
        if (m.Object(x, y) != object) continue;
        ++count;
        const int key[4] = {y, y, x, x};
        for (int e = 0; e < 4; ++e) {
          const bool better = e % 2 == 0 ? key[e] < best[e] : key[e] > best[e];
          if (better) best[e] = key[e], ties[e] = 1, bx[e] = x, by[e] = y;
          else if (key[e] == best[e]) ++ties[e];
        }
      }
    if (count < 3) continue;
    for (int e = 0; e < 4; ++e) {
      if (ties[e] != 1) continue;
      for (int rel = -1; rel < 4; ++rel) {  // -1: the object itself; 0..3 above, below, left of, right of
        static constexpr int kRelDx[4] = {0, 0, -1, 1}, kRelDy[4] = {-1, 1, 0, 0};
        const int gx = bx[e] + (rel < 0 ? 0 : kRelDx[rel]), gy = by[e] + (rel < 0 ? 0 : kRelDy[rel]);
        if (!Usable(m, gx, gy)) continue;
        Instruction in;
        in.kind = Kind::kGlobal, in.template_id = rel < 0 ? e : 4 + 4 * rel + e, in.object = object;
        in.goal_x = gx, in.goal_y = gy;
        Words(&in, {"go", "to", "the"});
        if (rel >= 0) {
          Append(&in, "cell");
          static const char* const kRel[4] = {"above", "below", "left", "right"};
          Append(&in, kRel[rel]);
          if (rel >= 2) Append(&in, "of");
          Append(&in, "the");
        }
        Words(&in, {kExtremes[e], kObjectNames[object]});
        Push(in, split, out);
      }
    }
  }
  for (int corner = 0; corner < 4; ++corner) {  // top left, top right, bottom left, bottom right
    const int gx = corner % 2 == 0 ? 0 : m.size - 1, gy = corner < 2 ? 0 : m.size - 1;
    if (!Usable(m, gx, gy)) continue;
    Instruction in;
    in.kind = Kind::kGlobal, in.template_id = 20 + corner, in.goal_x = gx, in.goal_y = gy;
    Words(&in, {"go", "to", "the", corner < 2 ? "top" : "bottom", corner % 2 == 0 ? "left" : "right", "corner"});
    Push(in, split, out);
  }
}

}  // namespace

const char* ObjectName(int object) {
  INFOBOT_CHECK(object >= 0 && object < kObjects);
  return kObjectNames[object];
}

int Map::GrassCells() const {
  int n = 0;
  for (uint8_t w : water) n += w == 0;
  return n;
}

int GenerateMap(const MapRules& rules, Rng& rng, Map* map) {
  INFOBOT_CHECK(rules.size >= 5 && rules.carve_steps >= 1 && rules.repeatable_min >= 0 &&
                rules.repeatable_min <= rules.repeatable_max);
  const size_t cells = static_cast<size_t>(rules.size) * static_cast<size_t>(rules.size);
  map->size = rules.size;
  map->water.resize(cells);
  map->object.resize(cells);
  for (int draws = 1; draws <= 100000; ++draws)
    if (DrawOnce(rules, rng, map)) return draws;
  throw RuntimeError("gridworld/puddle: 100000 maps in a row had too little grass for " + std::to_string(kUnique) +
                     " + " + std::to_string(rules.repeatable_max) +
                     " objects; raise carve_steps or lower repeatable_max");
}

bool Instruction::held_out() const {
  if (kind == Kind::kLocal) return (template_id + object) % 5 == 0;
  if (template_id >= 20) return template_id == 23;  // the bottom right corner
  return (template_id + (object - kUnique)) % 5 == 0;
}

std::string Instruction::Text() const {
  std::string s;
  for (int i = 0; i < length; ++i) {
    if (i) s += ' ';
    s += Vocabulary()[static_cast<size_t>(tokens[static_cast<size_t>(i)])];
  }
  return s;
}

const std::vector<std::string>& Vocabulary() {
  static const std::vector<std::string> words = [] {
    std::vector<std::string> v{"<pad>", "go", "to", "the", "cell", "of", "and", "one", "two", "above", "below", "left",
                               "right", "top", "bottom", "corner"};
    for (const char* e : kExtremes) v.push_back(e);
    for (const char* o : kObjectNames) v.push_back(o);
    return v;
  }();
  return words;
}

int WordId(const std::string& word) {
  const auto& v = Vocabulary();
  const auto it = std::find(v.begin(), v.end(), word);
  return it == v.end() ? -1 : static_cast<int>(it - v.begin());
}

void ListInstructions(const Map& map, bool local, bool global, Split split, std::vector<Instruction>* out) {
  out->clear();
  if (local) LocalInstructions(map, split, out);
  if (global) GlobalInstructions(map, split, out);
}

void OptimalReturns(const Map& map, int gx, int gy, const Returns& returns, double gamma, int horizon,
                    std::vector<double>* values, std::vector<double>* scratch) {
  const int n = map.size;
  values->assign(static_cast<size_t>(n * n), 0.0);
  scratch->assign(static_cast<size_t>(n * n), 0.0);
  for (int k = 0; k < horizon; ++k) {
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        double best = -1e300;
        for (int a = 0; a < 4; ++a) {
          int nx = x + kMoveDx[a], ny = y + kMoveDy[a];
          if (!map.Inside(nx, ny)) nx = x, ny = y;
          const bool goal = nx == gx && ny == gy;
          const double q = returns.Enter(map, nx, ny, gx, gy) + (goal ? 0.0 : gamma * (*values)[static_cast<size_t>(ny * n + nx)]);
          best = std::max(best, q);
        }
        (*scratch)[static_cast<size_t>(y * n + x)] = best;
      }
    values->swap(*scratch);
    if (*values == *scratch) break;  // a fixed point: every later sweep would give the same values
  }
}

}  // namespace infobot::gridworld::puddle
