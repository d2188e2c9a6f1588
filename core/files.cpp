// core/files.cpp — see files.h.
#include "core/files.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/error.h"

namespace infobot {

namespace {
[[noreturn]] void Fail(const std::string& path, const std::string& tmp, int fd, int err) {
  if (fd >= 0) close(fd);
  std::remove(tmp.c_str());
  throw RuntimeError("cannot write " + path + ": " + std::strerror(err) +
                     (err == ENOSPC || err == EFBIG || err == EDQUOT
                          ? " (the previous file, if any, is kept; free some space and resume)"
                          : " (is the folder writable?)"));
}
}  // namespace

void WriteFileAtomic(const std::string& path, std::string_view bytes) {
  const std::string tmp = path + ".tmp";
  const int fd = open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) Fail(path, tmp, -1, errno);
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) Fail(path, tmp, fd, n < 0 ? errno : EIO);
    done += static_cast<size_t>(n);
  }
  if (fsync(fd) != 0 && errno != EINVAL && errno != EROFS) Fail(path, tmp, fd, errno);
  if (close(fd) != 0) Fail(path, tmp, -1, errno);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) Fail(path, tmp, -1, errno);
}

}  // namespace infobot
