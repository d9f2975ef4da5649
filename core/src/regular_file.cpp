#include "regular_file.hpp"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mbobs/error.hpp"

namespace mbobs::detail {
namespace {

std::string fileKind(mode_t mode) {
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a file";
}

}  // namespace

int openRegularFile(const std::string& path, const std::string& cannotOpen) {
  // O_NONBLOCK so that open() itself returns on a FIFO without a writer; it has no effect on
  // the reads of a regular file, the only kind read on.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0)
    throw InputError(path + ": " + (cannotOpen.empty() ? "cannot read: " + std::string(std::strerror(errno)) : cannotOpen));
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    const bool folder = S_ISDIR(info.st_mode);
    ::close(fd);
    throw InputError(path + ": cannot read: " +
                     (folder ? std::string("it is a folder, not a file") : "it is not a regular file (" + fileKind(info.st_mode) + ")"));
  }
  return fd;
}

}  // namespace mbobs::detail
