// tests/core/error_test.cpp — suggestions, path joining, internal checks.
#include "core/error.h"

#include <catch2/catch.hpp>

using namespace infobot;

TEST_CASE("edit distance and closest match", "[error]") {
  CHECK(EditDistance("kitten", "sitting") == 3);
  CHECK(EditDistance("", "abc") == 3);
  CHECK(EditDistance("sotf", "soft") == 1);  // a transposition is one edit
  CHECK(ClosestMatch("num_agent", {"num_agents", "num_landmarks"}) == "num_agents");
  CHECK(ClosestMatch("zzzzzz", {"num_agents", "seed"}).empty());
}

TEST_CASE("JSON pointer paths escape ~ and /", "[error]") {
  CHECK(JoinPath("/scenario", "params") == "/scenario/params");
  CHECK(JoinPath("", "a/b~c") == "/a~1b~0c");
  CHECK(JoinPath("/seeds", size_t{2}) == "/seeds/2");
}

TEST_CASE("ConfigError puts the path first", "[error]") {
  const ConfigError e("/budget/num_envs", "expected an integer in [1, 4096], got 0");
  CHECK(std::string(e.what()) == "/budget/num_envs: expected an integer in [1, 4096], got 0");
  CHECK(std::string(ConfigError("", "x").what()) == "(document root): x");
}

TEST_CASE("internal checks print their operands", "[error]") {
  try {
    INFOBOT_CHECK_EQ(1 + 1, 3);
    FAIL("no throw");
  } catch (const std::logic_error& e) {
    CHECK_THAT(e.what(), Catch::Contains("1 + 1 == 3 (2 vs 3)"));
  }
}
