#include "image/temporary_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

#include <fmt/format.h>

#include "core/located_error.h"

namespace deflect {

std::filesystem::path temporary_sibling(const std::filesystem::path& target) {
  static std::atomic<unsigned long> counter{0};
  const std::string suffix = fmt::format(".tmp-{}-{}", ::getpid(), counter++);
  // Within a file name's 255 bytes: a valid output name of 250 could not be
  // written because its temporary sibling's name was too long.
  constexpr std::size_t kNameMax = 255;
  std::string name = target.filename().string();
  name.resize(std::min(name.size(), kNameMax - 1 - suffix.size()));
  return target.parent_path() / ("." + name + suffix);
}

TemporaryFile::TemporaryFile(std::filesystem::path target)
    : target_(std::move(target)), temp_(temporary_sibling(target_)) {}

TemporaryFile::~TemporaryFile() {
  if (!committed_) discard();
}

void TemporaryFile::discard() noexcept {
  std::error_code ec;
  std::filesystem::remove(temp_, ec);  // best effort: it may never have been created
}

bool replaceable_by_a_file(const std::filesystem::path& target) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::symlink_status(target, ec);
  return !std::filesystem::exists(st) || std::filesystem::is_regular_file(st) || std::filesystem::is_symlink(st);
}

void TemporaryFile::commit() {
  if (committed_) return;
  const DeferredSignals renaming;
  if (!replaceable_by_a_file(target_)) {
    discard();
    throw LocatedError(target_.string() + ": error: cannot replace it: it is not a file");
  }
  // Without fsync a crash shortly after the rename can leave the target
  // empty on some file systems: the rename reached the disk, the data not.
  const int fd = ::open(temp_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    discard();
    throw LocatedError(target_.string() + ": error: cannot finish writing (temporary file " +
                             temp_.string() + ": " + std::strerror(err) + ")");
  }
  const bool synced = ::fsync(fd) == 0;
  const int sync_err = errno;
  ::close(fd);
  if (!synced && sync_err != EINVAL) {  // EINVAL: this file system cannot sync
    discard();
    throw LocatedError(target_.string() + ": error: cannot flush to disk (" +
                             std::strerror(sync_err) + ")");
  }

  // A file it replaces keeps its permissions (a private image stays private).
  struct stat before {};
  if (::stat(target_.c_str(), &before) == 0 && S_ISREG(before.st_mode)) ::chmod(temp_.c_str(), before.st_mode & 07777);

  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec) {
    discard();
    throw LocatedError(target_.string() + ": error: cannot replace the file (" +
                             ec.message() + ")");
  }
  committed_ = true;
}

}  // namespace deflect
