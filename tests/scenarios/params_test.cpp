// tests/scenarios/params_test.cpp — parameter tables: defaults, types, ranges, unknown names.
#include "scenarios/params.h"

#include <catch2/catch.hpp>

using namespace infobot;
using namespace infobot::scenarios;

namespace {
ParamTable Table() {
  ParamTable t;
  t.Int("num_agents", 3, 1, 16, "agents").Float("damping", 0.25, 0.0, 1.0, "damping").Bool("walls", false, "walls")
      .Choice("contacts", "box2d", {"box2d", "soft", "none"}, "contact model");
  return t;
}
std::string ErrorOf(const Json& j) {
  try {
    Table().Resolve(j, "/scenario/params");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST_CASE("defaults fill every declared parameter", "[params]") {
  const Params p = Table().Resolve(Json(), "/p");
  CHECK(p.Int("num_agents") == 3);
  CHECK(p.Float("damping") == 0.25);
  CHECK_FALSE(p.Bool("walls"));
  CHECK(p.Str("contacts") == "box2d");
  CHECK(p.ToJson().size() == 4);
}

TEST_CASE("overrides are typed and range-checked", "[params]") {
  const Params p = Table().Resolve(Json::parse(R"({"num_agents": 6, "damping": 0, "contacts": "soft", "walls": true})"), "/p");
  CHECK(p.Int("num_agents") == 6);
  CHECK(p.Float("damping") == 0.0);
  CHECK(p.Str("contacts") == "soft");
  CHECK(p.Bool("walls"));
  CHECK(Table().Resolve(Json::parse(R"({"num_agents": 4.0})"), "/p").Int("num_agents") == 4);
}

TEST_CASE("bad parameters name the path and the fix", "[params]") {
  CHECK(ErrorOf(Json::parse(R"({"num_agents": "three"})")) ==
        "/scenario/params/num_agents: expected an integer in [1, 16], got \"three\"");
  CHECK(ErrorOf(Json::parse(R"({"num_agents": 17})")) == "/scenario/params/num_agents: expected an integer in [1, 16], got 17");
  CHECK(ErrorOf(Json::parse(R"({"num_agents": 2.5})")) == "/scenario/params/num_agents: expected an integer in [1, 16], got 2.5");
  CHECK(ErrorOf(Json::parse(R"({"damping": 1.5})")) == "/scenario/params/damping: expected a number in [0, 1], got 1.5");
  CHECK(ErrorOf(Json::parse(R"({"walls": 1})")) == "/scenario/params/walls: expected true or false, got 1");
  CHECK(ErrorOf(Json::parse(R"({"contacts": "sotf"})")) ==
        "/scenario/params/contacts: expected one of \"box2d\", \"soft\" or \"none\", got \"sotf\"; did you mean \"soft\"?");
  CHECK(ErrorOf(Json::parse(R"({"num_agent": 2})")) ==
        "/scenario/params/num_agent: unknown key; did you mean \"num_agents\"? (allowed: \"num_agents\", \"damping\", "
        "\"walls\", \"contacts\")");
  CHECK(ErrorOf(Json::parse(R"([1, 2])")) == "/scenario/params: expected a JSON object, got an array");
}

TEST_CASE("the table formats as rows with name, type, default and range", "[params]") {
  const std::string s = Table().Format("");
  CHECK_THAT(s, Catch::Contains("num_agents"));
  CHECK_THAT(s, Catch::Contains("[1, 16]"));
  CHECK_THAT(s, Catch::Contains("box2d | soft | none"));
}
