// core/zip_check.cpp — see zip_check.h. Field offsets are those of PKWARE's APPNOTE 6.3 (4.3.7
// local file header, 4.3.12 central directory header, 4.3.14-16 zip64 and end of central
// directory records, 4.5.3 the zip64 extended information field).
#include "core/zip_check.h"

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <string>

#include "core/error.h"

namespace infobot {

namespace {

constexpr uint32_t kLocalSig = 0x04034b50, kCentralSig = 0x02014b50, kEndSig = 0x06054b50;
constexpr uint32_t kZip64EndSig = 0x06064b50, kZip64LocatorSig = 0x07064b50;

// Little-endian reads that never run past the end: a read outside `bytes` is a damaged file.
struct Reader {
  std::string_view bytes;
  const std::string& what;

  [[noreturn]] void Damaged(const std::string& problem) const {
    throw RuntimeError(what + " is corrupt or not an infobot checkpoint: " + problem);
  }
  uint64_t Le(uint64_t at, int n, const char* field) const {
    if (at > bytes.size() || static_cast<uint64_t>(n) > bytes.size() - at)
      Damaged(std::string("its ") + field + " lies past the end of the file");
    uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return v;
  }
  uint32_t U16(uint64_t at, const char* f) const { return static_cast<uint32_t>(Le(at, 2, f)); }
  uint32_t U32(uint64_t at, const char* f) const { return static_cast<uint32_t>(Le(at, 4, f)); }
  uint64_t U64(uint64_t at, const char* f) const { return Le(at, 8, f); }
};

struct Directory {
  uint64_t entries = 0, size = 0, offset = 0;
};

// The end of central directory record (and its zip64 form where a field overflowed).
Directory FindDirectory(const Reader& r) {
  const std::string_view b = r.bytes;
  if (b.size() < 22) r.Damaged("it is too short to be a zip archive");
  uint64_t end = b.size() - 22;
  const uint64_t stop = end > 65535 ? end - 65535 : 0;  // the record ends with a comment of < 64 KiB
  while (r.U32(end, "end record") != kEndSig) {
    if (end == stop) r.Damaged("it has no end of central directory record");
    --end;
  }
  Directory d{r.U16(end + 10, "entry count"), r.U32(end + 12, "directory size"), r.U32(end + 16, "directory offset")};
  if (d.entries == 0xFFFF || d.size == 0xFFFFFFFF || d.offset == 0xFFFFFFFF) {
    if (end < 20 || r.U32(end - 20, "zip64 locator") != kZip64LocatorSig) r.Damaged("its zip64 locator is missing");
    const uint64_t at = r.U64(end - 20 + 8, "zip64 record offset");
    if (r.U32(at, "zip64 end record") != kZip64EndSig) r.Damaged("its zip64 end record is missing");
    d = {r.U64(at + 32, "zip64 entry count"), r.U64(at + 40, "zip64 directory size"),
         r.U64(at + 48, "zip64 directory offset")};
  }
  if (d.entries == 0) r.Damaged("it holds no entries");
  if (d.offset > b.size() || d.size > b.size() - d.offset) r.Damaged("its central directory lies past the end of the file");
  return d;
}

// Sizes and offset of a central directory entry, read from its zip64 field where they overflowed.
void Zip64Fields(const Reader& r, uint64_t extra, uint64_t extra_end, uint64_t* uncomp, uint64_t* comp, uint64_t* local) {
  while (extra + 4 <= extra_end) {
    const uint32_t id = r.U16(extra, "extra field"), len = r.U16(extra + 2, "extra field");
    uint64_t at = extra + 4;
    if (id == 0x0001) {
      for (uint64_t* v : {uncomp, comp, local})
        if (*v == 0xFFFFFFFF) {
          if (at + 8 > extra + 4 + len) r.Damaged("its zip64 extra field is short");
          *v = r.U64(at, "zip64 extra field");
          at += 8;
        }
      return;
    }
    extra += 4 + len;
  }
  if (*uncomp == 0xFFFFFFFF || *comp == 0xFFFFFFFF || *local == 0xFFFFFFFF) r.Damaged("a zip64 extra field is missing");
}

uLong Crc(std::string_view data) {
  uLong sum = crc32(0L, Z_NULL, 0);
  for (size_t done = 0; done < data.size();) {  // zlib's length is 32-bit: in pieces
    const uInt n = static_cast<uInt>(std::min<size_t>(data.size() - done, size_t{1} << 30));
    sum = crc32(sum, reinterpret_cast<const Bytef*>(data.data() + done), n);
    done += n;
  }
  return sum;
}

// The CRC-32 of a deflated entry's content, inflated in pieces into a fixed buffer: a damaged
// length cannot make this allocate, and it stops past `size` bytes.
uLong InflatedCrc(const Reader& r, std::string_view deflated, uint64_t size, const std::string& name) {
  z_stream z{};
  if (inflateInit2(&z, -MAX_WBITS) != Z_OK) throw RuntimeError("zlib's inflateInit2 failed");
  unsigned char out[1 << 14];
  uLong sum = crc32(0L, Z_NULL, 0);
  uint64_t total = 0;
  size_t fed = 0;
  int status = Z_OK;
  while (status != Z_STREAM_END) {
    if (z.avail_in == 0 && fed < deflated.size()) {
      const size_t n = std::min<size_t>(deflated.size() - fed, size_t{1} << 30);
      z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(deflated.data() + fed));
      z.avail_in = static_cast<uInt>(n);
      fed += n;
    }
    z.next_out = out;
    z.avail_out = sizeof out;
    status = inflate(&z, Z_NO_FLUSH);
    const size_t produced = sizeof out - z.avail_out;
    total += produced;
    // Z_BUF_ERROR with no input left: the stream is cut short.
    if ((status != Z_OK && status != Z_STREAM_END) || total > size) {
      inflateEnd(&z);
      r.Damaged("entry '" + name + "' does not inflate to its recorded size");
    }
    sum = crc32(sum, out, static_cast<uInt>(produced));
  }
  inflateEnd(&z);
  if (total != size) r.Damaged("entry '" + name + "' does not inflate to its recorded size");
  return sum;
}

}  // namespace

void CheckZipIntegrity(std::string_view bytes, const std::string& what) {
  const Reader r{bytes, what};
  const Directory d = FindDirectory(r);
  uint64_t at = d.offset;
  for (uint64_t i = 0; i < d.entries; ++i) {
    if (r.U32(at, "central directory") != kCentralSig) r.Damaged("its central directory is broken");
    const uint32_t method = r.U16(at + 10, "entry"), crc = r.U32(at + 16, "entry");
    uint64_t comp = r.U32(at + 20, "entry"), uncomp = r.U32(at + 24, "entry");
    const uint32_t name_len = r.U16(at + 28, "entry"), extra_len = r.U16(at + 30, "entry");
    const uint32_t comment_len = r.U16(at + 32, "entry");
    uint64_t local = r.U32(at + 42, "entry");
    const uint64_t name_at = at + 46;
    if (name_at + name_len > bytes.size()) r.Damaged("an entry name lies past the end of the file");
    const std::string name(bytes.substr(name_at, name_len));
    Zip64Fields(r, name_at + name_len, name_at + name_len + extra_len, &uncomp, &comp, &local);
    if (method != 0 && method != 8)
      r.Damaged("entry '" + name + "' uses compression method " + std::to_string(method) +
                ", which LibTorch does not write (0 stored, 8 deflated)");
    if (method == 0 && comp != uncomp) r.Damaged("entry '" + name + "' has two different sizes");
    if (r.U32(local, "local header") != kLocalSig) r.Damaged("entry '" + name + "' has no local header");
    const uint64_t data = local + 30 + r.U16(local + 26, "local header") + r.U16(local + 28, "local header");
    if (data > bytes.size() || comp > bytes.size() - data) r.Damaged("entry '" + name + "' lies past the end of the file");
    const std::string_view stored = bytes.substr(data, comp);
    const uLong sum = method == 0 ? Crc(stored) : InflatedCrc(r, stored, uncomp, name);
    if (sum != crc) r.Damaged("entry '" + name + "' fails its CRC-32 check");
    at = name_at + name_len + extra_len + comment_len;
  }
}

}  // namespace infobot
