// tests/runner/replay_test.cpp — the replay page's data (runner/replay.h) without a browser: one
// frame per state, one record per step, the drawing commands stored once, the insight copied,
// and an inline data block that no text can end; tests/cli/replay_test.sh opens real pages.
#include "runner/replay.h"

#include <catch2/catch.hpp>

#include "core/error.h"

using namespace infobot;
using namespace infobot::runner;

namespace {

// Always action 2 (forward); reports a fixed insight.
class Forward : public ActionSource {
 public:
  void Act(const float*, const float*, int32_t* d, float*) override {
    d[0] = 2;
    insight_.agents.assign(1, AgentInsight{{{0.1f, 0.2f, 0.7f}}, {}, {}, 0.25f});
  }
  std::string Name() const override { return "forward"; }
  const StepInsight* Insight() const override { return &insight_; }

 private:
  StepInsight insight_;
};

}  // namespace

TEST_CASE("replay data: a frame per state, a record per step, commands stored once", "[replay]") {
  auto s = scenarios::MakeScenario("gridworld/tmaze");
  Forward actor;
  ReplayOptions o;
  o.actor = &actor;
  o.episodes = 2;
  o.size = 96;
  o.header = {{"title", "</script><!--<script>"}};
  ReplayResult r;
  const std::string text = RecordReplay(s, o, &r);
  const Json d = Json::parse(text);
  REQUIRE(d["episodes"].size() == 2);
  REQUIRE(r.lengths.size() == 2);
  for (size_t e = 0; e < 2; ++e) {
    const Json& ep = d["episodes"][e];
    CHECK(ep["length"] == r.lengths[e]);
    CHECK(ep["steps"].size() == static_cast<size_t>(r.lengths[e]));
    CHECK(ep["frames"].size() == static_cast<size_t>(r.lengths[e]) + 1);
    for (const Json& f : ep["frames"])
      for (const Json& i : f) CHECK(i.get<size_t>() < d["cmds"].size());
    CHECK(ep["steps"][0]["a"][0]["d"] == Json::array({2}));
    CHECK(ep["steps"][0]["a"][0]["kl"].get<double>() == 0.25);
    CHECK(ep["steps"][0]["a"][0]["p"][0].size() == 3);
  }
  // A grid's cells repeat from frame to frame: far fewer distinct commands than drawn ones.
  size_t drawn = 0;
  for (const Json& f : d["episodes"][0]["frames"]) drawn += f.size();
  CHECK(d["cmds"].size() * 3 < drawn);
  CHECK(d["actor"] == "forward");
  CHECK(d["gate"].is_null());
  // The page: the data block holds no '<' at all, and the data reads back the same.
  const std::string page = ReplayPage(text);
  const size_t open = page.find("<script id=\"replay-data\" type=\"application/json\">");
  REQUIRE(open != std::string::npos);
  const size_t start = page.find('>', open) + 1, end = page.find("</script>", start);
  const std::string block = page.substr(start, end - start);
  CHECK(block.find('<') == std::string::npos);
  CHECK(Json::parse(block) == d);
  CHECK(Json::parse(block)["header"]["title"] == "</script><!--<script>");
  // The file: written whole, then kept unless forced.
  ReplayOptions w = o;
  w.out_file = "replay_test_page.html";
  std::remove(w.out_file.c_str());
  const ReplayResult first = WriteReplay(s, w);
  CHECK(first.bytes > 0);
  CHECK_THROWS_AS(WriteReplay(s, w), ConfigError);
  w.force = true;
  CHECK_NOTHROW(WriteReplay(s, w));
  std::remove(w.out_file.c_str());
}
