// runner/tensorboard.cpp — see tensorboard.h.
#include "runner/tensorboard.h"

#include <unistd.h>

#include <array>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "core/error.h"
#include "runner/run_files.h"

namespace infobot::runner::tensorboard {

namespace fs = std::filesystem;

namespace {

constexpr char kEventsPrefix[] = "events.out.tfevents.";

// Protobuf wire types.
constexpr int kVarint = 0, kFixed64 = 1, kLengthDelimited = 2, kFixed32 = 5;

void PutLittleEndian(uint64_t v, int bytes, std::string* out) {
  for (int i = 0; i < bytes; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

void PutVarint(uint64_t v, std::string* out) {
  while (v >= 0x80) {
    out->push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  out->push_back(static_cast<char>(v));
}

void PutKey(int field, int wire_type, std::string* out) {
  PutVarint((static_cast<uint64_t>(field) << 3) | wire_type, out);
}

void PutDouble(int field, double v, std::string* out) {
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  PutKey(field, kFixed64, out);
  PutLittleEndian(bits, 8, out);
}

void PutFloat(int field, float v, std::string* out) {
  uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  PutKey(field, kFixed32, out);
  PutLittleEndian(bits, 4, out);
}

void PutBytes(int field, const std::string& bytes, std::string* out) {
  PutKey(field, kLengthDelimited, out);
  PutVarint(bytes.size(), out);
  *out += bytes;
}

// Event's wall_time (1) and step (2), the fields every event here starts with.
std::string EventHeader(double wall_time, int64_t step) {
  std::string e;
  PutDouble(1, wall_time, &e);
  PutKey(2, kVarint, &e);
  PutVarint(static_cast<uint64_t>(step), &e);  // int64: negative values take ten bytes
  return e;
}

// Reads protobuf fields from a message; anything truncated or of an unknown wire type throws.
class WireReader {
 public:
  WireReader(const std::string& data, const std::string& where) : data_(data), where_(where) {}
  bool Done() const { return pos_ >= data_.size(); }
  void Key(int* field, int* wire_type) {
    const uint64_t key = Varint();
    *field = static_cast<int>(key >> 3);
    *wire_type = static_cast<int>(key & 7);
  }
  uint64_t Varint() {
    uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      const uint8_t b = Byte();
      v |= static_cast<uint64_t>(b & 0x7f) << shift;
      if (!(b & 0x80)) return v;
    }
    Fail("a varint longer than ten bytes");
  }
  uint64_t Fixed(int bytes) {
    uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= static_cast<uint64_t>(Byte()) << (8 * i);
    return v;
  }
  std::string Bytes() {
    const uint64_t n = Varint();
    if (n > data_.size() - pos_) Fail("a field longer than its message");
    std::string s = data_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  void Skip(int wire_type) {
    if (wire_type == kVarint)
      Varint();
    else if (wire_type == kFixed64)
      Fixed(8);
    else if (wire_type == kLengthDelimited)
      Bytes();
    else if (wire_type == kFixed32)
      Fixed(4);
    else
      Fail("wire type " + std::to_string(wire_type));
  }
  [[noreturn]] void Fail(const std::string& what) const {
    throw RuntimeError(where_ + ": a malformed event (" + what + ")");
  }

 private:
  uint8_t Byte() {
    if (pos_ >= data_.size()) Fail("truncated");
    return static_cast<uint8_t>(data_[pos_++]);
  }
  const std::string& data_;
  const std::string& where_;
  size_t pos_ = 0;
};

double AsDouble(uint64_t bits) {
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

float AsFloat(uint32_t bits) {
  float v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

Scalar DecodeValue(const std::string& data, const std::string& where) {
  WireReader r(data, where);
  Scalar s;
  while (!r.Done()) {
    int field, wire;
    r.Key(&field, &wire);
    if (field == 1 && wire == kLengthDelimited)
      s.tag = r.Bytes();
    else if (field == 2 && wire == kFixed32)
      s.value = AsFloat(static_cast<uint32_t>(r.Fixed(4)));
    else
      r.Skip(wire);
  }
  return s;
}

void DecodeSummary(const std::string& data, const std::string& where, std::vector<Scalar>* values) {
  WireReader r(data, where);
  while (!r.Done()) {
    int field, wire;
    r.Key(&field, &wire);
    if (field == 1 && wire == kLengthDelimited)
      values->push_back(DecodeValue(r.Bytes(), where));
    else
      r.Skip(wire);
  }
}

int DecodeSessionStatus(const std::string& data, const std::string& where) {
  WireReader r(data, where);
  int status = 0;
  while (!r.Done()) {
    int field, wire;
    r.Key(&field, &wire);
    if (field == 1 && wire == kVarint)
      status = static_cast<int>(r.Varint());
    else
      r.Skip(wire);
  }
  return status;
}

// The unix seconds in an events file name (-1 if it has none).
int64_t SecondsInName(const std::string& name) {
  if (!IsEventsFileName(name)) return -1;
  int64_t secs = 0;
  size_t i = sizeof(kEventsPrefix) - 1;
  if (i >= name.size() || !std::isdigit(static_cast<unsigned char>(name[i]))) return -1;
  for (; i < name.size() && std::isdigit(static_cast<unsigned char>(name[i])) && secs < (int64_t{1} << 40); ++i)
    secs = secs * 10 + (name[i] - '0');
  return secs;
}

}  // namespace

// Debian 12 has no libcrc32c-dev package (`apt-cache search crc32c` finds only a Python module), so
// this is the standard table-driven algorithm: the reflected Castagnoli polynomial 0x82F63B78,
// initial value and final xor 0xFFFFFFFF.
uint32_t Crc32c(const void* data, size_t size) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  const auto* p = static_cast<const uint8_t*>(data);
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) crc = table[(crc ^ p[i]) & 0xff] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

uint32_t MaskCrc(uint32_t crc) {
  return ((crc >> 15) | (crc << 17)) + 0xa282ead8u;
}

std::string FrameRecord(const std::string& data) {
  std::string length, out;
  PutLittleEndian(data.size(), 8, &length);
  out = length;
  PutLittleEndian(MaskCrc(Crc32c(length)), 4, &out);
  out += data;
  PutLittleEndian(MaskCrc(Crc32c(data)), 4, &out);
  return out;
}

std::string FileVersionEvent(double wall_time) {
  std::string e = EventHeader(wall_time, 0);
  PutBytes(3, "brain.Event:2", &e);
  return e;
}

std::string SessionStartEvent(double wall_time, int64_t step) {
  std::string log;
  PutKey(1, kVarint, &log);
  PutVarint(1, &log);  // SessionLog.START
  std::string e = EventHeader(wall_time, step);
  PutBytes(7, log, &e);
  return e;
}

std::string ScalarsEvent(double wall_time, int64_t step, const std::vector<Scalar>& values) {
  std::string summary;
  for (const Scalar& s : values) {
    std::string value;
    PutBytes(1, s.tag, &value);
    PutFloat(2, s.value, &value);
    PutBytes(1, value, &summary);
  }
  std::string e = EventHeader(wall_time, step);
  PutBytes(5, summary, &e);
  return e;
}

Event DecodeEvent(const std::string& data, const std::string& where) {
  WireReader r(data, where);
  Event e;
  while (!r.Done()) {
    int field, wire;
    r.Key(&field, &wire);
    if (field == 1 && wire == kFixed64)
      e.wall_time = AsDouble(r.Fixed(8));
    else if (field == 2 && wire == kVarint)
      e.step = static_cast<int64_t>(r.Varint());
    else if (field == 3 && wire == kLengthDelimited)
      e.file_version = r.Bytes();
    else if (field == 5 && wire == kLengthDelimited)
      DecodeSummary(r.Bytes(), where, &e.values);
    else if (field == 7 && wire == kLengthDelimited)
      e.session_status = DecodeSessionStatus(r.Bytes(), where);
    else
      r.Skip(wire);
  }
  return e;
}

std::vector<Event> ReadEventsFile(const std::string& path) {
  const std::string bytes = ReadFile(path);
  std::vector<Event> events;
  size_t pos = 0;
  auto u32 = [&bytes](size_t at) {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(static_cast<uint8_t>(bytes[at + i])) << (8 * i);
    return v;
  };
  while (pos < bytes.size()) {
    const std::string where = path + " (the record at byte " + std::to_string(pos) + ")";
    if (bytes.size() - pos < 12) throw RuntimeError(where + ": torn (its header is incomplete)");
    const std::string length = bytes.substr(pos, 8);
    if (MaskCrc(Crc32c(length)) != u32(pos + 8)) throw RuntimeError(where + ": its length's CRC does not match");
    uint64_t n = 0;
    for (int i = 0; i < 8; ++i) n |= static_cast<uint64_t>(static_cast<uint8_t>(length[i])) << (8 * i);
    if (n > bytes.size() - pos - 12 || bytes.size() - pos - 12 - n < 4)
      throw RuntimeError(where + ": torn (shorter than its length, " + std::to_string(n) + " bytes)");
    const std::string data = bytes.substr(pos + 12, n);
    if (MaskCrc(Crc32c(data)) != u32(pos + 12 + n)) throw RuntimeError(where + ": its data's CRC does not match");
    events.push_back(DecodeEvent(data, where));
    pos += 12 + n + 4;
  }
  return events;
}

std::string HostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof(buf) - 1) != 0) buf[0] = '\0';
  std::string name = buf;
  for (char& c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) c = '_';
  return name.empty() ? "localhost" : name;
}

bool IsEventsFileName(const std::string& name) {
  return name.rfind(kEventsPrefix, 0) == 0;
}

double UnixSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

EventsWriter::EventsWriter(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw RuntimeError("cannot create " + dir + ": " + ec.message());
  const double now = UnixSeconds();
  int64_t secs = static_cast<int64_t>(now);
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const int64_t s = SecondsInName(entry.path().filename().string());
    if (s >= secs) secs = s + 1;
  }
  path_ = (fs::path(dir) / (kEventsPrefix + std::to_string(secs) + "." + HostName())).string();
  out_.open(path_, std::ios::binary | std::ios::trunc);
  if (!out_) throw RuntimeError("cannot create " + path_ + ": " + std::strerror(errno));
  Write(FileVersionEvent(now));
}

void EventsWriter::Write(const std::string& event) {
  errno = 0;
  out_ << FrameRecord(event);
  out_.flush();
  if (!out_) {
    const std::string why = errno ? std::string(": ") + std::strerror(errno) : std::string();
    throw RuntimeError("cannot append to " + path_ + why + " (is the disk full?)");
  }
}

}  // namespace infobot::runner::tensorboard
