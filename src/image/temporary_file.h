#pragma once
// Write-then-rename, so a reader (or a crash) never sees a half-written
// output: data goes to a hidden file next to the target, which replaces the
// target only once complete. Same folder = same file system = atomic rename.
#include <filesystem>

#include "core/signal_cleanup.h"

namespace deflect {

// "<folder>/.<name>.tmp-<pid>-<counter>": unique per process and per call,
// hidden, and easy to recognise (and delete) if a crash leaves one behind.
std::filesystem::path temporary_sibling(const std::filesystem::path& target);

// Whether a finished file may be renamed over `target`: nothing is there, or
// a file, or a symbolic link (which the rename replaces, as editors do). Not
// a folder, pipe, device or socket.
bool replaceable_by_a_file(const std::filesystem::path& target);

// Owns a temporary sibling path. Nothing is created until the caller writes
// to path(); the file is removed on destruction unless commit() succeeded,
// and by the handler of install_cleanup_on_signal() if a signal ends the run.
class TemporaryFile {
 public:
  explicit TemporaryFile(std::filesystem::path target);
  ~TemporaryFile();
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  const std::filesystem::path& path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }
  bool committed() const { return committed_; }

  // Flushes the written data to disk, then renames it over the target. On
  // failure (a target replaceable_by_a_file refuses among them) throws
  // LocatedError, removes the temporary file and leaves the target as it was.
  void commit();

 private:
  void discard() noexcept;

  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
  RemovedOnSignal removed_on_signal_{temp_};  // Ctrl-C mid-write leaves nothing either
};

}  // namespace deflect
