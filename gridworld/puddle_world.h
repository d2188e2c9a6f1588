// gridworld/puddle_world.h — the puddle world's rule book as plain data and functions (no Env):
// the map generator, the instruction templates with their vocabulary and train/test split, and the
// exact optimal return by value iteration. gridworld/puddle.cpp is the scenario around it.
//
// After Janner, Narasimhan & Barzilay (2018, "Representation learning for grounded spatial
// reasoning", TACL; their generator in github.com/jannerm/spatial-reasoning, environment/):
//
//   Map        a size x size grid of grass and water. It starts as water and a random walk carves
//              grass: start cell uniform; each of `carve_steps` strokes picks a direction
//              uniformly, a width w uniform in {1, 2} and a length l uniform in {1..7}, carves the
//              rectangle from the walker l cells along that direction and w + 1 cells across
//              (rows r - floor(w/2) .. r + ceil(w/2), as the reference's bounds give; clamped to
//              the map) and moves the walker to the stroke's far end, which may be one past the
//              map's bottom or right edge; a width-1 stroke along that edge then carves nothing,
//              as the reference's slices do, so the grass can come in more than one piece (the
//              scenario starts the agent only where reaching the goal pays).
//              Objects stand on grass, one per cell: the 6 unique ones (triangle, star, diamond,
//              circle, heart, spade) once each, then `repeatable_min..repeatable_max` (uniform)
//              repeatable ones (rock, tree, horse, house; each drawn uniformly), each on a
//              uniformly drawn free grass cell. A map with fewer free grass cells than it needs
//              (objects, plus two cells for a start and a goal) is drawn again.
//   Rows y grow southwards (y = 0 is the top, "north"), columns x eastwards (x = 0 is the west).
//
// Instructions (our wording; each template's goal is computed from the map):
//   local   "go to the <unique>", "go to the cell <vertical> the <unique>" and "go to the cell
//           [<vertical> and] <horizontal> of the <unique>" (vertical: one|two above|below;
//           horizontal: one|two left|right): 25 offsets (dy, dx) in {-2..2}^2 from each unique object, as the
//           reference's local set ("two above and one left" ...). Valid when the cell is on the
//           map and not water (the reference's rule).
//   global  "go to the <extreme> <repeatable>" (northernmost, southernmost, westernmost,
//           easternmost), and "go to the cell above|below|left of|right of the <extreme>
//           <repeatable>", valid when that kind has at least 3 objects (the reference's rule) and
//           exactly one of them attains the extreme (the reference takes the first of a tie; we
//           drop the instruction, so every instruction names exactly one cell), and the cell is on
//           the map and not water (the reference does not check water for these; we do, so a goal
//           never costs the water penalty to reach); and "go to the top|bottom left|right
//           corner" (the map's own references, not in the reference's generator), valid when
//           that corner is not water.
//   Split   a (template, object) combination is held out for testing by a fixed rule: local
//           offset k (0..24, row-major from (-2, -2)) of unique object u when (k + u) % 5 == 0
//           (30 of 150); global template t (0..19: the 4 extremes, then 4 neighbours x 4
//           extremes) of repeatable kind r when (t + r) % 5 == 0 (16 of 80), and the bottom
//           right corner. Training never sees a held-out combination; each word of one appears in
//           training in other combinations.
//
// Returns: entering a cell pays water_reward if it is water and goal_reward if it is the goal
// (which ends the episode), minus step_cost each step (Janner et al.: goal 3, water -1, grass 0).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/rng.h"

namespace infobot::gridworld::puddle {

constexpr int kUnique = 6;      // triangle star diamond circle heart spade: object ids 0..5
constexpr int kRepeatable = 4;  // rock tree horse house: object ids 6..9
constexpr int kObjects = kUnique + kRepeatable;
constexpr int kNoObject = -1;
const char* ObjectName(int object);  // "triangle" ... "house"

constexpr int kLocalTemplates = 25;   // offsets (dy, dx), k = (dy + 2) * 5 + (dx + 2)
constexpr int kGlobalTemplates = 24;  // 0..3 extremes, 4..19 neighbours (4 + 4 * relation + extreme), 20..23 corners
constexpr int kMaxLength = 12;        // words in the longest instruction (the goal channel's L)
constexpr int kMaxInstructions = kUnique * kLocalTemplates + kRepeatable * 20 + 4;

struct MapRules {
  int size = 10;
  int carve_steps = 10;      // the reference's num_steps for its 10 x 10 maps
  int repeatable_min = 8;    // the reference's np.random.randint(8, 12): 8..11
  int repeatable_max = 11;
};

struct Map {
  int size = 0;
  std::vector<uint8_t> water;  // [size * size], row-major (y * size + x): 1 = water
  std::vector<int8_t> object;  // [size * size]: object id, or kNoObject
  bool Inside(int x, int y) const { return x >= 0 && y >= 0 && x < size && y < size; }
  bool Water(int x, int y) const { return water[static_cast<size_t>(y * size + x)] != 0; }
  int Object(int x, int y) const { return object[static_cast<size_t>(y * size + x)]; }
  int GrassCells() const;
};

// The random walk alone: fills *map (sized rules.size) with water and carves the grass.
void CarveWalk(const MapRules& rules, Rng& rng, Map* map);

// Draws a map into *map (its buffers sized once, so that a reset does not allocate). Returns the
// number of maps drawn (rejections + 1).
int GenerateMap(const MapRules& rules, Rng& rng, Map* map);

enum class Kind : int8_t { kLocal = 0, kGlobal = 1 };
enum class Split : int8_t { kTrain = 0, kTest = 1, kAll = 2 };

struct Instruction {
  Kind kind = Kind::kLocal;
  int template_id = 0;  // local: the offset k; global: t
  int object = kNoObject;
  int goal_x = 0, goal_y = 0;
  int length = 0;                                     // words
  std::array<int8_t, kMaxLength> tokens{};            // vocabulary ids, 0 after the last word
  bool held_out() const;                              // the split rule above
  std::string Text() const;                           // the words joined by spaces
};

// The fixed vocabulary, "<pad>" first (id 0).
const std::vector<std::string>& Vocabulary();
int WordId(const std::string& word);  // -1 when not in the vocabulary

// Every valid instruction of the kinds asked for on `map` whose combination belongs to `split`,
// appended to *out (cleared first; reserve kMaxInstructions to keep it allocation-free).
void ListInstructions(const Map& map, bool local, bool global, Split split, std::vector<Instruction>* out);

struct Returns {
  float goal = 3.f;
  float water = -1.f;
  float step_cost = 0.f;
  // The reward for entering cell (x, y) of `map` when the goal is (gx, gy).
  float Enter(const Map& map, int x, int y, int gx, int gy) const {
    float r = -step_cost;
    if (map.Water(x, y)) r += water;
    if (x == gx && y == gy) r += goal;
    return r;
  }
};

// The moves: 0 up (-y), 1 right (+x), 2 down (+y), 3 left (-x); off the map = stay.
constexpr int kMoveDx[4] = {0, 1, 0, -1};
constexpr int kMoveDy[4] = {-1, 0, 1, 0};

// The best discounted return sum_t gamma^t r_{t+1} from every cell within `horizon` steps (the
// episode limit), by `horizon` sweeps of finite-horizon value iteration: V_0 = 0,
// V_{k+1}(s) = max_a [r(s') + gamma * V_k(s') unless s' is the goal]; exact, not an estimate
// (the sweeps stop early at a fixed point, after which they would not change a value).
// *values: [size * size]; its buffer is reused.
void OptimalReturns(const Map& map, int gx, int gy, const Returns& returns, double gamma, int horizon,
                    std::vector<double>* values, std::vector<double>* scratch);

}  // namespace infobot::gridworld::puddle
