// tests/render/canvas_test.cpp — the drawing surface, PNG and GIF output, and that every particle
// scenario draws itself.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "render/canvas.h"
#include "core/error.h"
#include "scenarios/scenario.h"
#include "scenarios/vector_env.h"

using namespace infobot;

namespace {
std::string ReadBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}
}  // namespace

TEST_CASE("render: the canvas maps world coordinates (y up) and fills shapes", "[render]") {
  render::Canvas c(100, 50);
  c.SetView(-1, -1, 1, 1);  // aspect kept: 50 px per... 25 px per unit, centred
  c.Clear({1, 1, 1});
  c.Circle(0.5, 0.5, 0.2, {1, 0, 0});
  double px, py;
  c.ToPixels(0.5, 0.5, &px, &py);
  CHECK(px == Approx(62.5));
  CHECK(py == Approx(12.5));  // y up: above the centre line
  const auto rgb = c.Rgb8();
  const size_t at = (static_cast<size_t>(py) * 100 + static_cast<size_t>(px)) * 3;
  CHECK(rgb[at] == 255);
  CHECK(rgb[at + 1] == 0);
  CHECK(rgb[2] == 255);  // a corner stays white
}

TEST_CASE("render: a recording canvas lists each primitive in pixels, as the viewer redraws it", "[render]") {
  render::Canvas c(100, 50);
  c.SetView(-1, -1, 1, 1);  // 25 px per unit, the origin at pixel (50, 25)
  std::vector<std::string> cmds;
  c.Clear({1, 1, 1});  // not recorded yet
  c.Record(&cmds);
  c.Clear({1, 0.5, 0});
  c.Circle(0.5, 0.5, 0.2, {1, 0, 0}, 0.25);
  c.CircleOutline(0, 0, 1, {0, 0, 1}, 1.5);
  c.Rect(-1, -1, 0, 0, {0, 1, 0});
  c.Line(-1, 0, 1, 0, {0, 0, 0}, 2, true);
  c.Text(0, 0, "a \"b\"", 12, {0.2, 0.2, 0.2});
  c.TextPx(3, 4.04, "m", 9, {0, 0, 0});
  c.Record(nullptr);
  c.Circle(0, 0, 1, {0, 0, 0});  // not recorded any more
  const std::vector<std::string> want = {
      R"(["C","#ff8000"])",
      R"(["c",62.5,12.5,5,"#ff0000",0.25])",
      R"(["o",50,25,25,"#0000ff",1.5,1])",
      R"(["p",[25,50,50,50,50,25,25,25],"#00ff00",1])",
      R"(["l",25,25,75,25,"#000000",2,1])",
      R"(["t",50,25,"a \"b\"",12,"#333333",1])",
      R"(["t",3,4,"m",9,"#000000",0])"};
  CHECK(cmds == want);
}

TEST_CASE("render: PNG and GIF files; unwritable paths are named", "[render]") {
  const auto dir = std::filesystem::temp_directory_path() / "infobot_render_test";
  std::filesystem::create_directories(dir);
  render::Canvas c(32, 32);
  c.Clear({0.2, 0.4, 0.6});
  const std::string png = (dir / "a.png").string();
  c.WritePng(png);
  CHECK(ReadBytes(png).substr(1, 3) == "PNG");
  {
    render::GifWriter gif((dir / "a.gif").string(), 32, 32, 10);
    gif.AddFrame(c);
    c.Clear({1, 1, 1});
    gif.AddFrame(c);
    CHECK(gif.frames() == 2);
  }
  const std::string bytes = ReadBytes((dir / "a.gif").string());
  CHECK(bytes.substr(0, 6) == "GIF89a");
  CHECK(bytes.find("NETSCAPE2.0") != std::string::npos);
  CHECK(bytes.back() == ';');  // the GIF trailer: the file was closed properly
  REQUIRE_THROWS_WITH(c.WritePng("/nonexistent/dir/x.png"), Catch::Contains("/nonexistent/dir/x.png"));
  REQUIRE_THROWS_WITH(render::GifWriter("/nonexistent/dir/x.gif", 8, 8, 10), Catch::Contains("/nonexistent/dir/x.gif"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("render: every particle scenario draws its state", "[render][particles]") {
  for (const std::string name : {"particles/reference", "particles/speaker_listener", "particles/mordatch"}) {
    INFO(name);
    const auto s = scenarios::MakeScenario(name);
    scenarios::VectorEnv env(s, 1, 3);
    env.Reset();
    env.Step();
    render::Canvas c(120, 120);
    REQUIRE(env.env(0).Render(c));
    const auto rgb = c.Rgb8();
    int coloured = 0;
    for (size_t k = 0; k + 2 < rgb.size(); k += 3)
      coloured += (rgb[k] != rgb[k + 1] || rgb[k + 1] != rgb[k + 2]);  // not grey: a landmark colour
    CHECK(coloured > 20);
  }
}
