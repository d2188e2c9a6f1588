// core/zip_check.h — the integrity of a zip file (a LibTorch archive, i.e. an infobot checkpoint)
// checked before LibTorch reads it. LibTorch's reader trusts the file: a damaged archive can crash
// it inside its TorchScript parser (found by fuzz/checkpoint_fuzz.cpp), so a checkpoint's bytes are
// checked here first, against the zip format (PKWARE APPNOTE 6.3: end of central directory, zip64
// records, central directory entries, local headers) and each entry's CRC-32.
//
// What this catches: truncation, flipped bits, overwritten or spliced bytes — any damage short of a
// file crafted to carry consistent CRCs. A crafted file is outside it: like PyTorch's own loader,
// infobot reads only checkpoints from sources you trust.
#pragma once

#include <string_view>

namespace infobot {

// Throws RuntimeError "<what> is corrupt or not an infobot checkpoint: <the first problem found>"
// unless `bytes` is a complete
// zip file of stored or deflated entries, as LibTorch writes, whose every entry matches its CRC-32
// (a deflated entry is inflated in pieces to check it, never beyond its recorded size). `what` names the file ("checkpoint runs/x/checkpoints/latest.pt").
void CheckZipIntegrity(std::string_view bytes, const std::string& what);

}  // namespace infobot
