// runner/render_run.cpp — see render_run.h.
#include "runner/render_run.h"

#include <cstdio>
#include <filesystem>

#include "render/canvas.h"
#include "core/error.h"
#include "core/json_reader.h"
#include "core/rng.h"
#include "scenarios/random_policy.h"

namespace infobot::runner {

namespace fs = std::filesystem;
using scenarios::EnvIO;
using scenarios::ScenarioInfo;

namespace {

// Refuses, before touching the output folder, a scenario that cannot draw itself; then creates the
// folder and refuses an earlier render without --force. Returns the GIF's path.
std::string PrepareRenderDir(const scenarios::ScenarioPtr& scenario, const RenderOptions& o) {
  const ScenarioInfo& info = scenario->info();
  {
    auto probe = scenario->MakeEnv(SeedFor(o.seed, 0));
    std::vector<float> po(info.obs_size()), pg(info.goal_size()), pm(info.metric_names.size());
    EnvIO pio;
    pio.obs = po.data();
    pio.goal = pg.data();
    pio.metrics = pm.data();
    probe->Reset(pio);
    render::Canvas tiny(8, 8);
    if (!probe->Render(tiny))
      throw ConfigError("TARGET", "scenario " + info.name + " has no renderer yet (Env::Render); the particle scenarios "
                                                            "have one");
  }
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) throw RuntimeError("cannot create the output folder '" + o.out_dir + "': " + ec.message());
  const std::string gif_path = (fs::path(o.out_dir) / "episode.gif").string();
  if (!o.force && fs::exists(gif_path))
    throw ConfigError("--out", "'" + o.out_dir + "' already holds a render (episode.gif); pass --force to overwrite it "
                                                 "or choose another --out");
  // An earlier render's frames go too: a shorter render must not leave frames of the longer one.
  for (const auto& entry : fs::directory_iterator(o.out_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() == 13 && name.rfind("frame_", 0) == 0 && name.substr(9) == ".png") fs::remove(entry.path(), ec);
  }
  return gif_path;
}

}  // namespace

RenderResult RenderEpisodes(const scenarios::ScenarioPtr& scenario, const RenderOptions& o) {
  const ScenarioInfo& info = scenario->info();
  auto env = scenario->MakeEnv(SeedFor(o.seed, 0));
  const std::string gif_path = PrepareRenderDir(scenario, o);
  std::error_code ec;

  std::vector<float> obs(info.obs_size()), goal(info.goal_size()), reward(info.num_agents()),
      metrics(info.metric_names.size());
  std::vector<int32_t> disc(info.discrete_size());
  std::vector<float> cont(info.continuous_size());
  EnvIO io;
  io.discrete_actions = disc.data();
  io.continuous_actions = cont.data();
  io.obs = obs.data();
  io.goal = goal.data();
  io.reward = reward.data();
  io.metrics = metrics.data();
  // The default actor: uniform random actions.
  class Random : public ActionSource {
   public:
    Random(const ScenarioInfo& info, uint64_t seed) : policy_(info, seed) {}
    void Act(const float*, const float*, int32_t* d, float* c) override { policy_.Act(d, c); }
    std::string Name() const override { return "random policy"; }

   private:
    scenarios::RandomPolicy policy_;
  } random(info, SeedFor(o.seed, 1u << 30));
  ActionSource* actor = o.actor ? o.actor : &random;
  io.delivery = actor->Delivery();

  render::Canvas canvas(o.size, o.size);
  // Written under a temporary name and renamed when complete: a failed render leaves no half GIF.
  const std::string gif_tmp = gif_path + ".tmp";
  render::GifWriter gif(gif_tmp, o.size, o.size, std::max(1, o.frame_ms / 10));
  RenderResult result;
  result.gif = gif_path;
  result.actor = actor->Name();
  try {  // a failure (a full disk) leaves no temporary GIF behind
    auto frame = [&] {
      INFOBOT_CHECK(env->Render(canvas));
      gif.AddFrame(canvas);
      if (o.pngs) {
        char name[32];
        std::snprintf(name, sizeof(name), "frame_%03d.png", result.frames);
        const std::string path = (fs::path(o.out_dir) / name).string();
        canvas.WritePng(path);
        result.pngs.push_back(path);
      }
      ++result.frames;
    };
    for (int e = 0; e < o.episodes; ++e) {
      env->Reset(io);
      actor->EpisodeStart();
      frame();
      double ret = 0;
      for (int t = 0; t < info.max_episode_steps; ++t) {
        if (o.max_frames > 0 && result.frames >= o.max_frames) break;
        actor->Act(obs.data(), goal.data(), disc.data(), cont.data());
        const bool terminated = env->Step(io);
        for (float r : reward) ret += r / info.num_agents();
        frame();
        if (terminated) break;
      }
      result.returns.push_back(ret);
      if (o.max_frames > 0 && result.frames >= o.max_frames) break;
    }
    gif.Close();
  } catch (...) {
    std::error_code ignored;
    fs::remove(gif_tmp, ignored);
    throw;
  }
  fs::rename(gif_tmp, gif_path, ec);
  if (ec) throw RuntimeError("cannot move '" + gif_tmp + "' to '" + gif_path + "': " + ec.message());
  return result;
}

scenarios::ScenarioPtr ScenarioFromTarget(const std::string& target, const std::vector<std::string>& params) {
  Json spec;
  std::string where;
  const bool is_file = target.size() > 5 && target.substr(target.size() - 5) == ".json";
  if (is_file) {
    const Json doc = LoadJsonFile(target);
    spec = doc.is_object() && doc.contains("scenario") ? doc["scenario"] : doc;
    where = target + ":" + (doc.is_object() && doc.contains("scenario") ? "/scenario" : "");
  } else {
    spec = Json{{"name", target}};
    where = "";
  }
  if (!spec.is_object()) throw ConfigError(where.empty() ? "/scenario" : where, "must be an object with \"name\"");
  if (!spec.contains("params") || spec["params"].is_null()) spec["params"] = Json::object();
  for (const std::string& kv : params) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError("--param", "expected name=value, got '" + kv + "'");
    const std::string key = kv.substr(0, eq), text = kv.substr(eq + 1);
    Json value = Json::parse(text, nullptr, false);
    if (value.is_discarded()) value = text;
    if (spec["params"].is_object()) spec["params"][key] = value;
  }
  try {
    return scenarios::MakeScenario(spec, "/scenario");
  } catch (const ConfigError& e) {
    if (!is_file) throw;
    throw ConfigError(target + ":" + e.path(), e.detail());
  }
}

}  // namespace infobot::runner
