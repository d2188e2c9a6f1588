// tests/runner/tensorboard_test.cpp — the events files: CRC-32C against published check values, one
// record's framing and encoding against bytes derived by hand, a file written and read back, and the
// events files MetricsWriter keeps beside metrics.csv (fresh, resumed, started over).
#include "runner/tensorboard.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "runner/run_files.h"
#include "tests/runner/temp_dir.h"

using namespace infobot;
using namespace infobot::runner;
using namespace infobot::runner::tensorboard;
namespace fs = std::filesystem;

namespace {

using testing::TempDir;

std::string Bytes(std::initializer_list<int> bytes) {
  std::string s;
  for (int b : bytes) s.push_back(static_cast<char>(b));
  return s;
}

// The events files of a folder, in name order (the order TensorBoard reads them in).
std::vector<fs::path> EventsFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (IsEventsFileName(e.path().filename().string())) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// The value of `tag` in an event (NaN without one).
double ValueOf(const Event& e, const std::string& tag) {
  for (const Scalar& s : e.values)
    if (s.tag == tag) return s.value;
  return std::nan("");
}

}  // namespace

TEST_CASE("tensorboard: CRC-32C check values and TFRecord's mask", "[tensorboard]") {
  CHECK(Crc32c(std::string("123456789")) == 0xE3069283u);  // the standard check value
  CHECK(Crc32c(std::string(32, '\0')) == 0x8A9136AAu);     // RFC 3720, B.4: 32 bytes of zeros
  CHECK(Crc32c(std::string(32, '\xff')) == 0x62A8AB43u);   // RFC 3720, B.4: 32 bytes of ones
  CHECK(Crc32c(std::string()) == 0u);
  CHECK(MaskCrc(0) == 0xa282ead8u);
  // 0xf207be3a >> 15 = 0x0001e40f; 0xf207be3a << 17 = 0x7c740000 (mod 2^32); their or 0x7c75e40f;
  // + 0xa282ead8 = 0x1_1ef8cee7, mod 2^32 0x1ef8cee7.
  CHECK(MaskCrc(0xf207be3au) == 0x1ef8cee7u);
}

TEST_CASE("tensorboard: one scalar event's record, byte for byte", "[tensorboard]") {
  // Event { wall_time: 1.5, step: 3, summary { value { tag: "a", simple_value: 2.0 } } }
  const std::string event = Bytes({
      0x09,                                            // key: field 1 (wall_time), wire type 1 (fixed64)
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xf8, 0x3f,  // 1.5 = 0x3ff8000000000000, little-endian
      0x10, 0x03,                                      // field 2 (step), wire type 0 (varint): 3
      0x2a, 0x0a,                                      // field 5 (summary), wire type 2: 10 bytes
      0x0a, 0x08,                                      //   Summary field 1 (value), wire type 2: 8 bytes
      0x0a, 0x01, 0x61,                                //     Value field 1 (tag), wire type 2: "a"
      0x15,                                            //     field 2 (simple_value), wire type 5 (fixed32)
      0x00, 0x00, 0x00, 0x40,                          //     2.0f = 0x40000000, little-endian
  });
  REQUIRE(event.size() == 23);
  CHECK(ScalarsEvent(1.5, 3, {{"a", 2.0f}}) == event);
  // The frame: the length as uint64 LE; the masked CRC-32C of those 8 bytes (crc32c = 0xf207be3a,
  // masked 0x1ef8cee7, see above); the data; the masked CRC-32C of the data (crc32c = 0x99087d5b,
  // masked 0x9d3a1ce8). The CRCs are those of the Debian python3-crc32c module on the same bytes.
  CHECK(Crc32c(Bytes({0x17, 0, 0, 0, 0, 0, 0, 0})) == 0xf207be3au);
  CHECK(Crc32c(event) == 0x99087d5bu);
  const std::string record =
      Bytes({0x17, 0, 0, 0, 0, 0, 0, 0, 0xe7, 0xce, 0xf8, 0x1e}) + event + Bytes({0xe8, 0x1c, 0x3a, 0x9d});
  CHECK(FrameRecord(event) == record);

  const Event e = DecodeEvent(event, "test");
  CHECK(e.wall_time == 1.5);
  CHECK(e.step == 3);
  REQUIRE(e.values.size() == 1);
  CHECK(e.values[0].tag == "a");
  CHECK(e.values[0].value == 2.0f);
}

TEST_CASE("tensorboard: the file_version and SessionLog START events, byte for byte", "[tensorboard]") {
  // wall_time 0 (eight zero bytes), step 0, field 3 (file_version), wire type 2: 13 bytes.
  CHECK(FileVersionEvent(0) == Bytes({0x09, 0, 0, 0, 0, 0, 0, 0, 0, 0x10, 0x00, 0x1a, 0x0d}) + "brain.Event:2");
  // wall_time 1.5, step 135 (varint 0x87 0x01: 7 low bits 0x07 with the continuation bit, then 1),
  // field 7 (session_log), wire type 2: 2 bytes, SessionLog field 1 (status), varint: 1 (START).
  CHECK(SessionStartEvent(1.5, 135) ==
        Bytes({0x09, 0, 0, 0, 0, 0, 0, 0xf8, 0x3f, 0x10, 0x87, 0x01, 0x3a, 0x02, 0x08, 0x01}));
  const Event e = DecodeEvent(SessionStartEvent(1.5, 135), "test");
  CHECK(e.step == 135);
  CHECK(e.session_status == 1);
  CHECK(DecodeEvent(FileVersionEvent(2), "test").file_version == "brain.Event:2");
  CHECK(DecodeEvent(ScalarsEvent(0, -5, {}), "test").step == -5);  // int64 as a ten-byte varint
}

TEST_CASE("tensorboard: a file written and read back; damage is refused by name", "[tensorboard]") {
  const fs::path dir = TempDir("tb_roundtrip") / "tb";  // created by the writer
  std::string path;
  {
    EventsWriter w(dir.string());
    path = w.path();
    w.Write(ScalarsEvent(100.25, 10, {{"return", 1.5f}, {"eval/test/success", 0.25f}}));
    w.Write(ScalarsEvent(101.5, 20, {{"return", -3.0f}}));
  }
  CHECK(fs::path(path).parent_path() == dir);
  const std::string name = fs::path(path).filename().string(), host = HostName();
  REQUIRE(name.size() > 21 + host.size());
  const std::string secs = name.substr(20, name.size() - 21 - host.size());  // events.out.tfevents.<secs>.<host>
  CHECK(name == "events.out.tfevents." + secs + "." + host);
  CHECK(std::all_of(secs.begin(), secs.end(), [](char c) { return c >= '0' && c <= '9'; }));
  CHECK(std::abs(std::stod(secs) - UnixSeconds()) < 60);
  const std::vector<Event> events = ReadEventsFile(path);
  REQUIRE(events.size() == 3);
  CHECK(events[0].file_version == "brain.Event:2");
  CHECK(events[0].wall_time > 1.5e9);  // the clock, in unix seconds
  CHECK(events[1].wall_time == 100.25);
  CHECK(events[1].step == 10);
  CHECK(ValueOf(events[1], "return") == 1.5);
  CHECK(ValueOf(events[1], "eval/test/success") == 0.25);
  CHECK(events[2].step == 20);
  CHECK(ValueOf(events[2], "return") == -3.0);

  // A second writer in the same second still gets a new name, and it sorts after the first.
  const std::string second = EventsWriter(dir.string()).path();
  CHECK(second > path);
  CHECK(EventsFiles(dir).size() == 2);

  std::string bytes = ReadFile(path);
  std::string damaged = bytes;
  damaged[30] ^= 1;  // inside the first record's data
  WriteFileAtomic(path, damaged);
  CHECK_THROWS_WITH(ReadEventsFile(path), Catch::Contains(path) && Catch::Contains("data's CRC does not match"));
  damaged = bytes;
  damaged[0] ^= 1;  // its length
  WriteFileAtomic(path, damaged);
  CHECK_THROWS_WITH(ReadEventsFile(path), Catch::Contains("length's CRC does not match"));
  WriteFileAtomic(path, bytes.substr(0, bytes.size() - 3));  // a torn last record
  CHECK_THROWS_WITH(ReadEventsFile(path), Catch::Contains("torn"));
  CHECK_THROWS_WITH(DecodeEvent(Bytes({0x2a, 0x05, 0x0a}), "x"), Catch::Contains("x: a malformed event"));
}

TEST_CASE("tensorboard: the host name in file names keeps to [A-Za-z0-9._-]", "[tensorboard]") {
  const std::string host = HostName();
  CHECK_FALSE(host.empty());
  for (char c : host) CHECK((std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-'));
}

TEST_CASE("tensorboard: MetricsWriter's events file holds every row's finite columns at its step", "[tensorboard]") {
  const fs::path dir = TempDir("tb_metrics");
  const std::vector<std::string> cols = {"step", "update", "return", "eval/test/success"};
  auto row = [](int u) {
    return Json{{"step", 10 * u},
                {"update", u},
                {"return", u == 2 ? Json() : Json(0.5 * u)},
                {"eval/test/success", u == 4 ? Json(std::nan("")) : Json(0.125 * u)}};
  };
  {
    MetricsWriter w(dir.string(), cols, -1);
    for (int u = 1; u <= 5; ++u) w.Write(row(u));
  }
  std::vector<fs::path> files = EventsFiles(dir / "tb");
  REQUIRE(files.size() == 1);
  std::vector<Event> events = ReadEventsFile(files[0].string());
  const MetricsTable t = ReadMetricsCsv((dir / "metrics.csv").string());
  REQUIRE(t.rows.size() == 5);
  REQUIRE(events.size() == 6);  // file_version, then one event per row
  CHECK(events[0].file_version == "brain.Event:2");
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const Event& e = events[r + 1];
    CHECK(e.step == static_cast<int64_t>(t.rows[r][0]));
    CHECK(e.wall_time > 1.5e9);
    CHECK(std::isnan(ValueOf(e, "step")));  // the step is the event's, not a scalar
    size_t finite = 0;
    for (size_t k = 1; k < cols.size(); ++k) {
      const double v = t.rows[r][k];
      if (std::isnan(v)) {
        CHECK(std::isnan(ValueOf(e, cols[k])));  // empty and NaN cells are left out
      } else {
        CHECK(ValueOf(e, cols[k]) == static_cast<float>(v));
        ++finite;
      }
    }
    CHECK(e.values.size() == finite);
  }

  // Resumed from the checkpoint at update 3: a second file, opening with a START just after the
  // last kept row (step 30), so TensorBoard drops the first file's steps 40 and 50.
  {
    MetricsWriter w(dir.string(), cols, 3);
    w.Write(Json{{"step", 40}, {"update", 4}, {"return", 9.0}});
  }
  files = EventsFiles(dir / "tb");
  REQUIRE(files.size() == 2);
  events = ReadEventsFile(files[1].string());
  REQUIRE(events.size() == 3);
  CHECK(events[0].file_version == "brain.Event:2");
  CHECK(events[1].session_status == 1);
  CHECK(events[1].step == 31);
  CHECK(events[2].step == 40);
  CHECK(ValueOf(events[2], "return") == 9.0);
  CHECK(events[2].values.size() == 2);  // update and return

  // Started afresh: the old events files go.
  const std::string fresh = MetricsWriter(dir.string(), cols, -1).events_path();
  files = EventsFiles(dir / "tb");
  REQUIRE(files.size() == 1);
  CHECK(files[0].string() == fresh);
  CHECK(ReadEventsFile(fresh).size() == 1);
}

TEST_CASE("tensorboard: an events file that cannot be written is refused by name", "[tensorboard]") {
  const fs::path dir = TempDir("tb_fail");
  WriteFileAtomic((dir / "tb").string(), "a file where the folder should be");
  CHECK_THROWS_WITH(MetricsWriter(dir.string(), {"step", "update"}, -1), Catch::Contains((dir / "tb").string()));
}
