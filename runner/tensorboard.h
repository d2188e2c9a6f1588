// runner/tensorboard.h — TensorBoard event files for a run's scalars, without TensorFlow or protobuf.
//
// An events file (events.out.tfevents.<unix-seconds>.<hostname>) is a sequence of TFRecords:
//
//   uint64 length (little-endian) | uint32 masked CRC32C of those 8 bytes | data | uint32 masked CRC32C of data
//
// where each record's data is one serialised tensorflow.Event (tensorboard/compat/proto/event.proto):
//
//   Event   { double wall_time = 1; int64 step = 2; oneof what { string file_version = 3;
//             Summary summary = 5; SessionLog session_log = 7; ... } }
//   Summary { repeated Value value = 1; }   Value { string tag = 1; float simple_value = 2; ... }
//   SessionLog { SessionStatus status = 1; }   START = 1
//
// The protobuf wire encoding is written by hand (varints, fixed64 doubles, fixed32 floats,
// length-delimited messages): only these few fields are needed. The first event of every file is
// file_version "brain.Event:2". ReadEventsFile reads such files back (the tests use it).
#pragma once

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace infobot::runner::tensorboard {

// CRC-32C (Castagnoli), as TFRecord frames use it.
uint32_t Crc32c(const void* data, size_t size);
inline uint32_t Crc32c(const std::string& s) {
  return Crc32c(s.data(), s.size());
}
// TFRecord's masked CRC: ((crc >> 15) | (crc << 17)) + 0xa282ead8.
uint32_t MaskCrc(uint32_t crc);
// One TFRecord: the framing around `data`.
std::string FrameRecord(const std::string& data);

struct Scalar {
  std::string tag;
  float value = 0;
};
// Serialised Event messages.
std::string FileVersionEvent(double wall_time);                 // file_version "brain.Event:2"
std::string SessionStartEvent(double wall_time, int64_t step);  // session_log { status: START }
std::string ScalarsEvent(double wall_time, int64_t step, const std::vector<Scalar>& values);

// An Event as ReadEventsFile decodes it (fields it does not know are skipped).
struct Event {
  double wall_time = 0;
  int64_t step = 0;
  std::string file_version;  // "" unless the event is a file_version
  int session_status = 0;    // the session_log's status (1: START), 0 without one
  std::vector<Scalar> values;
};
// Decodes one serialised Event; a malformed message is a RuntimeError mentioning `where`.
Event DecodeEvent(const std::string& data, const std::string& where);
// Reads every record of an events file, checking both CRCs of each; a torn or damaged record is a
// RuntimeError naming the file and the record's offset.
std::vector<Event> ReadEventsFile(const std::string& path);

// This machine's name for events file names: gethostname(), with every character outside
// [A-Za-z0-9._-] replaced by '_' ("localhost" if it has none).
std::string HostName();
// Whether a file name is an events file's (it starts with "events.out.tfevents.").
bool IsEventsFileName(const std::string& name);

// Appends events to a new events file in `dir` (created as needed), flushing after each event so
// a killed process keeps what it wrote. Failures are RuntimeErrors naming the file.
class EventsWriter {
 public:
  // Creates dir/events.out.tfevents.<unix-seconds>.<hostname> and writes its file_version event.
  // The seconds are the clock's, or one more than the newest events file already in `dir` if that
  // is not older: names then sort in the order the files were written, which is the order
  // TensorBoard reads them in.
  explicit EventsWriter(const std::string& dir);
  EventsWriter(const EventsWriter&) = delete;
  EventsWriter& operator=(const EventsWriter&) = delete;
  // Frames and appends one serialised Event.
  void Write(const std::string& event);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ofstream out_;
};

// The current time in unix seconds (an event's wall_time).
double UnixSeconds();

}  // namespace infobot::runner::tensorboard
