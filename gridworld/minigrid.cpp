// gridworld/minigrid.cpp — see minigrid.h.
#include "gridworld/minigrid.h"

#include <algorithm>

#include "core/error.h"

namespace infobot::gridworld {

const char* ObjectName(int id) {
  static const char* kNames[kNumObjectIds] = {"unseen", "empty", "wall", "floor", "door", "key",
                                              "ball",   "box",   "goal", "lava",  "agent"};
  return id >= 0 && id < kNumObjectIds ? kNames[id] : "?";
}

const char* ColorName(int id) {
  static const char* kNames[kNumColors] = {"red", "green", "blue", "purple", "yellow", "grey"};
  return id >= 0 && id < kNumColors ? kNames[id] : "?";
}

void Grid::Resize(int width, int height) {
  INFOBOT_CHECK(width > 0 && height > 0);
  w_ = width;
  h_ = height;
  cells_.assign(static_cast<size_t>(width) * height, Cell{});
}

void Grid::WallRect(int x, int y, int w, int h) {
  for (int i = 0; i < w; ++i) {
    Set(x + i, y, MakeWall());
    Set(x + i, y + h - 1, MakeWall());
  }
  for (int j = 0; j < h; ++j) {
    Set(x, y + j, MakeWall());
    Set(x + w - 1, y + j, MakeWall());
  }
}

StepOutcome MiniGrid::Step(int action) {
  StepOutcome out;
  ++step_count;
  const int fx = FrontX(), fy = FrontY();
  const Cell front = grid.Get(fx, fy);
  switch (action) {
    case kTurnLeft: agent_dir = (agent_dir + 3) % 4; break;
    case kTurnRight: agent_dir = (agent_dir + 1) % 4; break;
    case kForward:
      if (CanOverlap(front) && grid.Inside(fx, fy)) {
        agent_x = fx;
        agent_y = fy;
      }
      if (front.type == kGoal) {
        out.terminated = out.reached_goal = true;
        out.reward = SuccessReward();
      } else if (front.type == kLava) {
        out.terminated = out.entered_lava = true;
      }
      break;
    case kPickup:
      if (CanPickup(front) && carrying.type == kEmpty) {
        carrying = front;
        grid.Set(fx, fy, Cell{});
        out.picked_up = true;
      }
      break;
    case kDrop:
      if (front.type == kEmpty && grid.Inside(fx, fy) && carrying.type != kEmpty) {
        grid.Set(fx, fy, carrying);
        carrying = Cell{};
      }
      break;
    case kToggle:
      if (front.type == kDoor) {
        Cell door = front;
        if (door.state == kDoorLocked) {
          // Door.toggle: a key of the door's colour unlocks and opens it (the key is kept).
          if (carrying.type == kKey && carrying.color == door.color) door.state = kDoorOpen;
        } else {
          door.state = door.state == kDoorOpen ? kDoorClosed : kDoorOpen;
        }
        out.toggled_door = door.state != front.state;
        grid.Set(fx, fy, door);
      } else if (front.type == kBox) {
        grid.Set(fx, fy, Cell{});  // Box.toggle replaces the box by its (empty) contents
      }
      break;
    default: break;  // kDone: nothing
  }
  return out;
}

void ComputeView(const MiniGrid& m, int V, bool see_through_walls, Cell* view, uint8_t* mask) {
  const int fx = kDirDx[m.agent_dir], fy = kDirDy[m.agent_dir];
  const int rx = -fy, ry = fx;  // the agent's right
  const int half = V / 2;
  // Equivalent to Grid.slice(get_view_exts) followed by (agent_dir + 1) rotate_left()s: view cell
  // (i, j) lies V-1-j cells ahead and i-V/2 cells to the right (pinned against a transcription of
  // the slice-and-rotate in the tests).
  const int W = m.grid.width();
  const int x00 = m.agent_x + fx * (V - 1) - rx * half, y00 = m.agent_y + fy * (V - 1) - ry * half;  // view (0, 0)
  const int x11 = m.agent_x + rx * half, y11 = m.agent_y + ry * half;                            // view (V-1, V-1)
  if (m.grid.Inside(x00, y00) && m.grid.Inside(x11, y11)) {
    // The whole view is inside the grid: walk it with index strides, no bounds checks.
    const Cell* cells = m.grid.cells().data();
    const int step_i = ry * W + rx, step_j = -(fy * W + fx);
    const Cell* row = cells + y00 * W + x00;
    for (int j = 0; j < V; ++j, row += step_j) {
      const Cell* c = row;
      for (int i = 0; i < V; ++i, c += step_i) view[j * V + i] = *c;
    }
  } else {
    for (int j = 0; j < V; ++j) {
      const int ahead = V - 1 - j;
      for (int i = 0; i < V; ++i) {
        const int side = i - half;
        view[j * V + i] = m.grid.Get(m.agent_x + fx * ahead + rx * side, m.agent_y + fy * ahead + ry * side);
      }
    }
  }
  if (see_through_walls) {
    std::fill(mask, mask + V * V, uint8_t{1});
  } else {
    // Grid.process_vis: sweep rows away from the agent; light spreads to the right, then to the
    // left, and one row up, only out of transparent cells. (Two branch-free versions, with row bit
    // sets and with the light carried in a register, both measured slower: in real levels these
    // branches predict well.)
    std::fill(mask, mask + V * V, uint8_t{0});
    mask[(V - 1) * V + half] = 1;
    for (int j = V - 1; j >= 0; --j) {
      uint8_t* mr = mask + j * V;
      uint8_t* up = j > 0 ? mr - V : nullptr;
      const Cell* vr = view + j * V;
      for (int i = 0; i < V - 1; ++i) {
        if (!mr[i] || !SeeBehind(vr[i])) continue;
        mr[i + 1] = 1;
        if (up) up[i + 1] = up[i] = 1;
      }
      for (int i = V - 1; i > 0; --i) {
        if (!mr[i] || !SeeBehind(vr[i])) continue;
        mr[i - 1] = 1;
        if (up) up[i - 1] = up[i] = 1;
      }
    }
  }
  view[(V - 1) * V + half] = m.carrying;  // the agent sees what it carries in its own cell
}

int ChannelsPerCell(Encoding e) { return e == Encoding::kIds ? 3 : kNumObjectIds + kNumColors + kNumStates; }

void EncodeCells(const Cell* cells, const uint8_t* mask, int V, Encoding e, float* out) {
  const int C = ChannelsPerCell(e);
  if (e == Encoding::kIds) {
    for (int i = 0; i < V; ++i)
      for (int j = 0; j < V; ++j) {
        float* o = out + (i * V + j) * 3;
        const Cell c = cells[j * V + i];
        const bool seen = mask[j * V + i] != 0;
        o[0] = seen ? c.type : 0.f;
        o[1] = seen ? c.color : 0.f;
        o[2] = seen ? c.state : 0.f;
      }
    return;
  }
  std::fill(out, out + V * V * C, 0.f);
  for (int i = 0; i < V; ++i) {
    for (int j = 0; j < V; ++j) {
      float* o = out + (i * V + j) * C;
      Cell c{kUnseen, 0, 0};
      if (mask[j * V + i]) c = cells[j * V + i];
      if (e == Encoding::kIds) {
        o[0] = c.type;
        o[1] = c.color;
        o[2] = c.state;
      } else {
        o[c.type] = 1.f;
        o[kNumObjectIds + c.color] = 1.f;
        o[kNumObjectIds + kNumColors + c.state] = 1.f;
      }
    }
  }
}

}  // namespace infobot::gridworld
