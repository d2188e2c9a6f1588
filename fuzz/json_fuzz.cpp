// fuzz/json_fuzz.cpp — libFuzzer harness over the strict JSON reader (core/json_reader.h) and the
// experiment loader (runner/experiment.h).
//
// Input: the bytes of an experiment file. Expected: a ConfigError naming the JSON path, or a plan.
// A plan must survive `infobot validate`'s round trip: PlanToJson's output parses and loads back to
// the same resolved variants. Bugs: any other exception, an INFOBOT_CHECK failure, a sanitizer
// report, a hang or a blown memory limit (libFuzzer's -timeout and -rss_limit_mb).
// Seeds (INFOBOT_FUZZ_SEEDS): every preset, its validate output, and each variant's run config.
#include <dirent.h>

#include <algorithm>

#include "core/json_reader.h"
#include "fuzz/fuzz_util.h"
#include "runner/experiment.h"

using namespace infobot;

namespace {

std::vector<std::string> Presets() {
  const std::string dir = std::string(INFOBOT_SOURCE_DIR) + "/scenarios/presets";
  std::vector<std::string> files;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string name = e->d_name;
      if (name.size() > 5 && name.substr(name.size() - 5) == ".json") files.push_back(dir + "/" + name);
    }
    closedir(d);
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) fuzz::Bug("no presets found in " + dir);
  return files;
}

void WriteSeeds(const std::string& out) {
  int n = 0;
  for (const std::string& file : Presets()) {
    const Json doc = LoadJsonFile(file);
    fuzz::WriteSeed(out, "preset-" + std::to_string(n++), doc.dump(2));
    const runner::Plan plan = runner::LoadPlan(doc);
    fuzz::WriteSeed(out, "validate-" + std::to_string(n++), runner::PlanToJson(plan).dump(2));
    for (const auto& v : plan.variants) fuzz::WriteSeed(out, "run-" + std::to_string(n++), v.RunConfig(0).dump(2));
  }
  std::printf("json_fuzz: %d seeds in %s\n", n, out.c_str());
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* dir = fuzz::SeedDir()) {
    WriteSeeds(dir);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Json doc;
  if (!fuzz::Accepts("ParseJson", [&] { doc = ParseJson(text, "fuzz.json"); })) return 0;
  runner::Plan plan;
  if (!fuzz::Accepts("LoadPlan", [&] { plan = runner::LoadPlan(doc); })) return 0;
  // `infobot validate` prints PlanToJson: what it prints must load back to the same variants.
  std::string printed;
  runner::Plan back;
  const bool reloaded = fuzz::Accepts("validate round trip", [&] {
    printed = runner::PlanToJson(plan).dump(2);
    back = runner::LoadPlan(ParseJson(printed, "validate output"));
  });
  if (!reloaded) fuzz::Bug("the validate output of an accepted plan is refused:\n" + printed);
  if (back.variants.size() != plan.variants.size()) fuzz::Bug("the validate output has another variant count");
  for (size_t i = 0; i < plan.variants.size(); ++i)
    if (back.variants[i].resolved != plan.variants[i].resolved || back.variants[i].variant != plan.variants[i].variant)
      fuzz::Bug("variant " + plan.variants[i].variant + " resolves differently after validate:\n" +
                plan.variants[i].resolved.dump() + "\nvs\n" + back.variants[i].resolved.dump());
  return 0;
}
