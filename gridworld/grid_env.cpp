// gridworld/grid_env.cpp — see grid_env.h.
#include "gridworld/grid_env.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/canvas.h"
#include "core/error.h"

namespace infobot::gridworld {

using scenarios::AgentSpec;
using scenarios::EnvIO;
using scenarios::ParamTable;
using scenarios::Params;
using scenarios::Space;

namespace {

GoalChannel ParseGoal(const std::string& s) {
  if (s == "relative") return GoalChannel::kRelative;
  if (s == "egocentric") return GoalChannel::kEgocentric;
  if (s == "image") return GoalChannel::kImage;
  if (s == "object") return GoalChannel::kObject;
  return GoalChannel::kNone;
}

int ImageSize(const GridOptions& o) { return o.view_size * o.view_size * ChannelsPerCell(o.encoding); }

int GoalSize(const GridOptions& o) {
  switch (o.goal) {
    case GoalChannel::kRelative:
    case GoalChannel::kEgocentric: return 2;
    case GoalChannel::kImage: return ImageSize(o);
    case GoalChannel::kObject: return 3 + kNumColors;
    case GoalChannel::kNone: return 0;
  }
  return 0;
}

// Encodes V x V cells in the configured encoding and layout.
void EncodeImage(const GridOptions& o, const Cell* cells, const uint8_t* mask, float* scratch, float* out) {
  const int V = o.view_size, C = ChannelsPerCell(o.encoding);
  if (!o.chw) {
    EncodeCells(cells, mask, V, o.encoding, out);
    return;
  }
  EncodeCells(cells, mask, V, o.encoding, scratch);
  for (int i = 0; i < V; ++i)
    for (int j = 0; j < V; ++j)
      for (int c = 0; c < C; ++c) out[(c * V + j) * V + i] = scratch[(i * V + j) * C + c];
}

render::Rgb ColorRgb(int color) {
  static const render::Rgb kRgb[kNumColors] = {{1.0, 0.0, 0.0},     {0.0, 1.0, 0.0},   {0.0, 0.0, 1.0},
                                               {0.44, 0.15, 0.76}, {1.0, 1.0, 0.0},  {0.39, 0.39, 0.39}};
  return kRgb[color < kNumColors ? color : kGrey];
}

}  // namespace

void AddGridParams(ParamTable& t, int default_view, const std::vector<std::string>& goal_channels,
                   const std::string& default_goal) {
  t.Int("view_size", default_view, 3, 31, "side V of the egocentric view (odd; MiniGrid's agent_view_size)")
      .Bool("see_through_walls", false, "skip MiniGrid's occlusion (every cell of the view visible)")
      .Choice("encoding", "onehot", {"onehot", "ids"},
              "per view cell: one-hot object/colour/state (20 floats) or MiniGrid's 3 ids")
      .Choice("image_layout", "hwc", {"hwc", "chw"},
              "order of the view: MiniGrid's (column, row, channel), or channel-first for the cnn body")
      .Bool("direction_in_obs", true, "append the agent's direction one-hot (4) to the observation")
      .Choice("goal_channel", default_goal, goal_channels, "what the goal channel holds (see gridworld/grid_env.h)");
}

GridOptions ReadGridOptions(const Params& p) {
  GridOptions o;
  o.view_size = static_cast<int>(p.Int("view_size"));
  o.see_through_walls = p.Bool("see_through_walls");
  o.encoding = p.Str("encoding") == "ids" ? Encoding::kIds : Encoding::kOneHot;
  o.chw = p.Str("image_layout") == "chw";
  o.direction_in_obs = p.Bool("direction_in_obs");
  o.goal = ParseGoal(p.Str("goal_channel"));
  return o;
}

void CheckGridParams(const Params& p, const std::string& path) {
  if (p.Int("view_size") % 2 == 0)
    throw ConfigError(JoinPath(path, "view_size"),
                      "must be odd (the agent sits at the centre of the view's bottom row), got " +
                          std::to_string(p.Int("view_size")));
}

AgentSpec GridAgentSpec(const GridOptions& o) {
  AgentSpec a;
  a.name = "agent";
  const int V = o.view_size, C = ChannelsPerCell(o.encoding);
  const float high = o.encoding == Encoding::kIds ? static_cast<float>(kNumObjectIds - 1) : 1.f;
  if (o.direction_in_obs)
    a.observation = Space::Box({ImageSize(o) + 4}, 0.f, high);
  else
    a.observation = o.chw ? Space::Box({C, V, V}, 0.f, high) : Space::Box({V, V, C}, 0.f, high);
  if (o.goal == GoalChannel::kRelative || o.goal == GoalChannel::kEgocentric)
    a.goal = Space::Box({2}, -1.f, 1.f);
  else
    a.goal = Space::Box({GoalSize(o)}, 0.f, o.goal == GoalChannel::kImage ? high : 1.f);
  a.discrete_actions = Space::Discrete(kNumActions);
  return a;
}

std::string GridGoalDoc(const GridOptions& o) {
  switch (o.goal) {
    case GoalChannel::kRelative: return "target position relative to the agent, [(tx-x)/W, (ty-y)/H]";
    case GoalChannel::kEgocentric: return "target offset in the agent's frame, [ahead, right] / max(W, H)";
    case GoalChannel::kImage: return "top-down V x V window centred on the target, in the observation's encoding";
    case GoalChannel::kObject: return "one-hot target object type (key, ball, box) + one-hot colour (6)";
    case GoalChannel::kNone: return "none";
  }
  return "";
}

GridEnv::GridEnv(const GridScenario& spec, uint64_t seed) : Env(seed), spec_(spec) {
  const int V = spec.grid_options().view_size;
  view_.resize(static_cast<size_t>(V) * V);
  mask_.resize(static_cast<size_t>(V) * V);
  scratch_.resize(static_cast<size_t>(ImageSize(spec.grid_options())));
  m_.max_steps = spec.grid_options().max_steps;
  m_.grid.Resize(spec.grid_options().width, spec.grid_options().height);
}

void GridEnv::Reset(const EnvIO& io) {
  m_.step_count = 0;
  m_.carrying = Cell{};
  m_.max_steps = options().max_steps;
  Generate();
  const int n = static_cast<int>(spec_.info().metric_names.size());
  std::fill(io.metrics, io.metrics + n, 0.f);
  Write(io);
}

bool GridEnv::AfterStep(int action, const StepOutcome& o, float* reward, float* metrics) {
  (void)action, (void)reward;
  if (o.reached_goal) metrics[0] = 1.f;
  return o.terminated;
}

bool GridEnv::Step(const EnvIO& io) {
  const int action = io.discrete_actions[0];
  const StepOutcome o = m_.Step(action);
  float reward = o.reward;
  const bool done = AfterStep(action, o, &reward, io.metrics);
  io.reward[0] = reward;
  Write(io);
  return done;
}

void GridEnv::Write(const EnvIO& io) {
  const GridOptions& o = options();
  const int V = o.view_size;
  ComputeView(m_, V, o.see_through_walls, view_.data(), mask_.data());
  EncodeImage(o, view_.data(), mask_.data(), scratch_.data(), io.obs);
  if (o.direction_in_obs) {
    float* d = io.obs + ImageSize(o);
    for (int k = 0; k < 4; ++k) d[k] = k == m_.agent_dir ? 1.f : 0.f;
  }
  const int dx = target_x_ - m_.agent_x, dy = target_y_ - m_.agent_y;
  switch (o.goal) {
    case GoalChannel::kRelative:
      io.goal[0] = static_cast<float>(dx) / static_cast<float>(o.width);
      io.goal[1] = static_cast<float>(dy) / static_cast<float>(o.height);
      break;
    case GoalChannel::kEgocentric: {
      const int fx = kDirDx[m_.agent_dir], fy = kDirDy[m_.agent_dir];
      const float s = static_cast<float>(std::max(o.width, o.height));
      io.goal[0] = static_cast<float>(dx * fx + dy * fy) / s;
      io.goal[1] = static_cast<float>(dx * -fy + dy * fx) / s;
      break;
    }
    case GoalChannel::kImage: {
      const int half = V / 2;
      for (int j = 0; j < V; ++j)
        for (int i = 0; i < V; ++i) {
          view_[j * V + i] = m_.grid.Get(target_x_ - half + i, target_y_ - half + j);
          mask_[j * V + i] = 1;
        }
      EncodeImage(o, view_.data(), mask_.data(), scratch_.data(), io.goal);
      break;
    }
    case GoalChannel::kObject: {
      std::fill(io.goal, io.goal + 3 + kNumColors, 0.f);
      if (target_.type >= kKey && target_.type <= kBox) io.goal[target_.type - kKey] = 1.f;
      io.goal[3 + target_.color] = 1.f;
      break;
    }
    case GoalChannel::kNone: break;
  }
}

void GridEnv::SaveState(scenarios::StateWriter& w) const {
  w.Put(m_.grid.width());
  w.Put(m_.grid.height());
  for (const Cell& c : m_.grid.cells()) w.Put(c);
  w.Put(m_.agent_x);
  w.Put(m_.agent_y);
  w.Put(m_.agent_dir);
  w.Put(m_.carrying);
  w.Put(m_.step_count);
  w.Put(target_x_);
  w.Put(target_y_);
  w.Put(target_);
  w.PutRng(rng_);
  SaveExtra(w);
}

namespace {
// A cell whose type, colour and state are MiniGrid's (the padding byte zero).
Cell GetCell(scenarios::StateReader& r, const char* field) {
  const Cell c = r.Get<Cell>();
  if (c.type >= kNumObjectIds || c.color >= kNumColors || c.state >= kNumStates || c.pad != 0)
    scenarios::StateReader::Refuse(field, "type " + std::to_string(c.type) + ", colour " + std::to_string(c.color) +
                                              ", state " + std::to_string(c.state) + " (MiniGrid has " +
                                              std::to_string(kNumObjectIds) + " types, " + std::to_string(kNumColors) +
                                              " colours, " + std::to_string(kNumStates) + " states)");
  return c;
}
}  // namespace

void GridEnv::LoadState(scenarios::StateReader& r) {
  const int w = r.Get<int>(), h = r.Get<int>();
  if (w <= 0 || h <= 0 || w > options().width || h > options().height)
    throw RuntimeError("grid state of " + std::to_string(w) + "x" + std::to_string(h) +
                       " does not fit this scenario (a checkpoint of another level size?)");
  m_.grid.Resize(w, h);
  for (Cell& c : m_.grid.cells()) c = GetCell(r, "grid cell");
  m_.agent_x = r.GetIn("grid agent x", 0, w - 1);
  m_.agent_y = r.GetIn("grid agent y", 0, h - 1);
  m_.agent_dir = r.GetIn("grid agent direction", 0, 3);
  m_.carrying = GetCell(r, "carried object");
  m_.step_count = r.GetIn("grid step count", 0, 1 << 30);
  target_x_ = r.GetIn("grid target x", -1, w - 1);
  target_y_ = r.GetIn("grid target y", -1, h - 1);
  target_ = GetCell(r, "grid target object");
  r.GetRng(rng_);
  LoadExtra(r);
}

bool GridEnv::AgentCell(int agent, int* x, int* y) const {
  if (agent != 0) return false;
  *x = m_.agent_x;
  *y = m_.agent_y;
  return true;
}

std::string GridEnv::CellLabel(int x, int y) const {
  const Cell c = m_.grid.Get(x, y);
  return c.type == kEmpty ? "floor" : ObjectName(c.type);
}

void DrawCell(render::Canvas& cv, const Cell& c, int x, int y, int h) {
  const double x0 = x, y0 = h - 1 - y, x1 = x + 1, y1 = h - y;
  const double cx = x + 0.5, cy = y0 + 0.5;
  const render::Rgb col = ColorRgb(c.color);
  switch (c.type) {
    case kWall: cv.Rect(x0, y0, x1, y1, ColorRgb(kGrey)); break;
    case kFloor: cv.Rect(x0 + 0.03, y0 + 0.03, x1 - 0.03, y1 - 0.03, {col.r / 2, col.g / 2, col.b / 2}); break;
    case kGoal: cv.Rect(x0, y0, x1, y1, ColorRgb(kGreen)); break;
    case kLava: cv.Rect(x0, y0, x1, y1, {1.0, 0.5, 0.0}); break;
    case kDoor:
      if (c.state == kDoorOpen) {
        cv.Line(x0 + 0.05, y0 + 0.05, x0 + 0.05, y1 - 0.05, col, 2);
        cv.Line(x1 - 0.05, y0 + 0.05, x1 - 0.05, y1 - 0.05, col, 2);
      } else {
        cv.Rect(x0, y0, x1, y1, col);
        cv.Rect(x0 + 0.06, y0 + 0.06, x1 - 0.06, y1 - 0.06, {0, 0, 0}, c.state == kDoorLocked ? 0.4 : 1.0);
        if (c.state == kDoorLocked)
          cv.Rect(cx - 0.05, cy - 0.2, cx + 0.05, cy + 0.2, col);
        else
          cv.Circle(x1 - 0.2, cy, 0.06, col);
      }
      break;
    case kKey:
      cv.Circle(cx, cy + 0.18, 0.14, col);
      cv.Rect(cx - 0.04, cy - 0.3, cx + 0.04, cy + 0.1, col);
      cv.Rect(cx, cy - 0.3, cx + 0.14, cy - 0.22, col);
      break;
    case kBall: cv.Circle(cx, cy, 0.31, col); break;
    case kBox:
      cv.Rect(x0 + 0.12, y0 + 0.12, x1 - 0.12, y1 - 0.12, col);
      cv.Rect(x0 + 0.18, y0 + 0.18, x1 - 0.18, y1 - 0.18, {0, 0, 0});
      cv.Line(x0 + 0.12, cy, x1 - 0.12, cy, col, 2);
      break;
    default: break;
  }
}

void DrawAgent(render::Canvas& cv, int x, int y, int dir, int h) {
  const double cx = x + 0.5, cy = h - 1 - y + 0.5;
  // Forward in world coordinates (y up): MiniGrid's +y (south) is down.
  const double fx = kDirDx[dir], fy = -kDirDy[dir];
  const double px = -fy, py = fx;
  const double pts[6] = {cx + 0.38 * fx,              cy + 0.38 * fy,
                         cx - 0.3 * fx + 0.3 * px,    cy - 0.3 * fy + 0.3 * py,
                         cx - 0.3 * fx - 0.3 * px,    cy - 0.3 * fy - 0.3 * py};
  cv.Polygon(pts, 3, {1.0, 0.0, 0.0});
}

void DrawCellMapOverlay(render::Canvas& cv, const scenarios::CellMap& map, int h) {
  const double top = map.Max();
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) {
      const double v = map.value[static_cast<size_t>(y) * map.width + x];
      if (std::isnan(v)) continue;
      const double t = top > 0 ? std::clamp(v / top, 0.0, 1.0) : 0.0;
      // white (0) -> yellow -> red (the maximum)
      const render::Rgb c{1.0, 1.0 - 0.85 * t, t < 0.5 ? 1.0 - 2 * t : 0.0};
      cv.Rect(x + 0.04, h - 1 - y + 0.04, x + 0.96, h - y - 0.04, c, 0.8);
      if (cv.scale() >= 40) {  // cells large enough to carry their number
        char num[32];
        std::snprintf(num, sizeof num, "%.3g", v);
        cv.Text(x + 0.5, h - 1 - y + 0.5, num, std::min(14.0, cv.scale() / 4), {0, 0, 0});
      }
    }
  char line[160];
  std::snprintf(line, sizeof line, "%s  (max %.3g)", map.title.c_str(), std::isnan(top) ? 0.0 : top);
  cv.TextPx(6, 16, line, 13, {1, 1, 1});
}

void GridEnv::DrawLevel(render::Canvas& cv, bool shade_view) const {
  const int W = m_.grid.width(), H = m_.grid.height();
  // Frame the cells that hold something (a MultiRoom level fills a corner of its 25x25 grid),
  // with room above for a title line.
  int x0 = W, y0 = H, x1 = -1, y1 = -1;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (m_.grid.Get(x, y).type != kEmpty) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  if (x1 < 0) x0 = y0 = 0, x1 = W - 1, y1 = H - 1;
  cv.SetView(x0, H - 1 - y1, x1 + 1, H - y0 + 0.8);
  cv.Clear({0, 0, 0});
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) DrawCell(cv, m_.grid.Get(x, y), x, y, H);
  for (int x = 0; x <= W; ++x) cv.Line(x, 0, x, H, {0.2, 0.2, 0.2}, 1);
  for (int y = 0; y <= H; ++y) cv.Line(0, y, W, y, {0.2, 0.2, 0.2}, 1);
  if (shade_view) {
    const GridOptions& o = options();
    const int V = o.view_size, half = V / 2;
    std::vector<Cell> view(static_cast<size_t>(V) * V);
    std::vector<uint8_t> mask(static_cast<size_t>(V) * V);
    ComputeView(m_, V, o.see_through_walls, view.data(), mask.data());
    const int fx = kDirDx[m_.agent_dir], fy = kDirDy[m_.agent_dir];
    for (int j = 0; j < V; ++j)
      for (int i = 0; i < V; ++i) {
        if (!mask[j * V + i]) continue;
        const int wx = m_.agent_x + fx * (V - 1 - j) - fy * (i - half);
        const int wy = m_.agent_y + fy * (V - 1 - j) + fx * (i - half);
        if (!m_.grid.Inside(wx, wy)) continue;
        cv.Rect(wx, H - 1 - wy, wx + 1, H - wy, {1, 1, 1}, 0.22);
      }
  }
}

bool GridEnv::Render(render::Canvas& cv) const {
  DrawLevel(cv, true);
  DrawAgent(cv, m_.agent_x, m_.agent_y, m_.agent_dir, m_.grid.height());
  char line[120];
  std::snprintf(line, sizeof line, "step %d/%d%s%s", m_.step_count, m_.max_steps,
                m_.carrying.type != kEmpty ? "  carrying " : "",
                m_.carrying.type != kEmpty ? ObjectName(m_.carrying.type) : "");
  cv.TextPx(6, 16, line, 13, {1, 1, 1});
  return true;
}

bool GridEnv::RenderCellMap(render::Canvas& cv, const scenarios::CellMap& map) const {
  DrawLevel(cv, false);
  DrawCellMapOverlay(cv, map, m_.grid.height());
  return true;
}

}  // namespace infobot::gridworld
