// core/files.h — writing a file so that a reader sees the old content or the new, never a part:
// the bytes go to PATH.tmp (written, flushed to disk), then replace PATH by a rename. On any
// failure (disk full, a file size limit, an unwritable folder) PATH.tmp is removed, PATH is left as
// it was, and the error names the file and the system's reason.
#pragma once

#include <string>
#include <string_view>

namespace infobot {

// Throws RuntimeError "cannot write PATH: <reason> (...)" and leaves PATH untouched on failure.
void WriteFileAtomic(const std::string& path, std::string_view bytes);

}  // namespace infobot
