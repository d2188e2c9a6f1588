// tests/core/zip_check_test.cpp — the zip integrity check that runs before LibTorch reads a
// checkpoint: complete archives of stored and deflated entries pass (plain and zip64 end records),
// and every truncation, a flipped bit in any entry, a damaged deflate stream, an unknown compression
// method and a broken directory are refused.
#include "core/zip_check.h"

#include <zlib.h>

#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "core/error.h"

using namespace infobot;

namespace {

void Put(std::string& s, uint64_t v, int n) {
  for (int i = 0; i < n; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

// Raw deflate (zip method 8), as LibTorch's writer compresses its code entries.
std::string Deflate(const std::string& in) {
  z_stream z{};
  REQUIRE(deflateInit2(&z, 6, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY) == Z_OK);
  std::string out(deflateBound(&z, in.size()), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  REQUIRE(deflate(&z, Z_FINISH) == Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

// A zip of stored (or, with method 8, deflated) entries laid out as LibTorch writes one (APPNOTE 6.3): local headers with a data
// descriptor flag and zero sizes, the sizes and CRCs in the central directory, optionally the zip64
// end records with the plain record's fields saturated.
std::string MakeZip(const std::vector<std::pair<std::string, std::string>>& entries, bool zip64 = false,
                    uint16_t method = 0) {
  std::string out, dir;
  for (const auto& [name, content] : entries) {
    const uint64_t local = out.size();
    const uint32_t crc = crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(content.data()),
                               static_cast<uInt>(content.size()));
    const std::string data = method == 8 ? Deflate(content) : content;
    Put(out, 0x04034b50, 4), Put(out, 0, 2), Put(out, 0x0808, 2), Put(out, method, 2), Put(out, 0, 4);
    Put(out, 0, 4), Put(out, 0, 4), Put(out, 0, 4), Put(out, name.size(), 2), Put(out, 0, 2);
    out += name + data;
    Put(dir, 0x02014b50, 4), Put(dir, 0, 2), Put(dir, 0, 2), Put(dir, 0x0808, 2), Put(dir, method, 2);
    Put(dir, 0, 4), Put(dir, crc, 4), Put(dir, data.size(), 4), Put(dir, content.size(), 4);
    Put(dir, name.size(), 2), Put(dir, 0, 2), Put(dir, 0, 2), Put(dir, 0, 2), Put(dir, 0, 2), Put(dir, 0, 4);
    Put(dir, local, 4);
    dir += name;
  }
  const uint64_t dir_at = out.size();
  out += dir;
  if (zip64) {
    const uint64_t rec = out.size();
    Put(out, 0x06064b50, 4), Put(out, 44, 8), Put(out, 0, 2), Put(out, 0, 2), Put(out, 0, 4), Put(out, 0, 4);
    Put(out, entries.size(), 8), Put(out, entries.size(), 8), Put(out, dir.size(), 8), Put(out, dir_at, 8);
    Put(out, 0x07064b50, 4), Put(out, 0, 4), Put(out, rec, 8), Put(out, 1, 4);
  }
  Put(out, 0x06054b50, 4), Put(out, 0, 2), Put(out, 0, 2);
  Put(out, zip64 ? 0xFFFF : entries.size(), 2), Put(out, zip64 ? 0xFFFF : entries.size(), 2);
  Put(out, zip64 ? 0xFFFFFFFF : dir.size(), 4), Put(out, zip64 ? 0xFFFFFFFF : dir_at, 4), Put(out, 0, 2);
  return out;
}

const std::vector<std::pair<std::string, std::string>> kEntries = {
    {"archive/data.pkl", "pickled module"}, {"archive/data/0", std::string(300, '\x07')}, {"archive/version", "3\n"}};

}  // namespace

TEST_CASE("zip check: complete archives pass, plain and zip64, stored and deflated", "[zip]") {
  CHECK_NOTHROW(CheckZipIntegrity(MakeZip(kEntries), "checkpoint a.pt"));
  CHECK_NOTHROW(CheckZipIntegrity(MakeZip(kEntries, true), "checkpoint a.pt"));
  CHECK_NOTHROW(CheckZipIntegrity(MakeZip(kEntries, false, 8), "checkpoint a.pt"));
  CHECK_NOTHROW(CheckZipIntegrity(MakeZip(kEntries, true, 8), "checkpoint a.pt"));
}

TEST_CASE("zip check: every truncation is refused", "[zip]") {
  for (int form = 0; form < 4; ++form) {
    const bool zip64 = form % 2;
    const std::string zip = MakeZip(kEntries, zip64, form < 2 ? 0 : 8);
    for (size_t n = 0; n < zip.size(); ++n) {
      INFO("zip64 " << zip64 << ", the first " << n << " of " << zip.size() << " bytes");
      CHECK_THROWS_WITH(CheckZipIntegrity(zip.substr(0, n), "checkpoint a.pt"),
                        Catch::StartsWith("checkpoint a.pt is corrupt or not an infobot checkpoint: "));
    }
  }
}

TEST_CASE("zip check: a flipped bit in an entry's data names the entry", "[zip]") {
  const std::string zip = MakeZip(kEntries);
  const size_t at = zip.find(std::string(300, '\x07'));
  for (int bit = 0; bit < 8; ++bit) {
    std::string bad = zip;
    bad[at + 150] ^= static_cast<char>(1 << bit);
    CHECK_THROWS_WITH(CheckZipIntegrity(bad, "checkpoint a.pt"), Catch::Contains("entry 'archive/data/0' fails its CRC-32 check"));
  }
  // Any single changed byte anywhere is refused or leaves the data intact: it never passes with
  // different entry contents.
  int refused = 0;
  for (size_t i = 0; i < zip.size(); ++i) {
    std::string bad = zip;
    bad[i] ^= 0x5A;
    try {
      CheckZipIntegrity(bad, "x");
    } catch (const RuntimeError&) {
      ++refused;
      continue;
    }
    // Passed: only bytes the check does not read changed (versions, flags, times, names' copy in
    // the local header), never an entry's data.
    for (const auto& e : kEntries) CHECK(bad.find(e.second) != std::string::npos);
  }
  CHECK(refused > static_cast<int>(zip.size()) / 2);
}

TEST_CASE("zip check: not a zip, a compressed entry, a broken directory", "[zip]") {
  CHECK_THROWS_WITH(CheckZipIntegrity("this is not a checkpoint", "f"), Catch::Contains("too short") ||
                                                                          Catch::Contains("no end of central directory"));
  CHECK_THROWS_WITH(CheckZipIntegrity(std::string(100, 'x'), "f"), Catch::Contains("no end of central directory record"));
  CHECK_THROWS_WITH(CheckZipIntegrity(MakeZip(kEntries, false, 12), "f"), Catch::Contains("uses compression method 12"));
  // A deflated entry whose stream is damaged, or which inflates to another size.
  std::string deflated = MakeZip({{"archive/code.py", std::string(5000, 'a') + "def f(): pass"}}, false, 8);
  std::string bad = deflated;
  bad[50] ^= 0x21;  // inside the deflated data (30-byte header, 15-byte name)
  CHECK_THROWS_WITH(CheckZipIntegrity(bad, "f"), Catch::Contains("entry 'archive/code.py'"));
  bad = deflated;
  const size_t size_at = bad.find("PK\x01\x02") + 24;
  bad[size_at] ^= 0x01;
  CHECK_THROWS_WITH(CheckZipIntegrity(bad, "f"), Catch::Contains("does not inflate to its recorded size"));
  std::string zip = MakeZip(kEntries);
  zip[zip.find("PK\x01\x02")] = 'Q';
  CHECK_THROWS_WITH(CheckZipIntegrity(zip, "f"), Catch::Contains("central directory is broken"));
}
