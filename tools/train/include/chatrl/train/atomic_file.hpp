// SPDX-License-Identifier: MIT
// atomic_file.hpp: how chatrl's host tools (chat-train, chat-bench) write an output file so that a user's
// existing file survives every failure. The content goes to PATH.tmp (same directory, so the rename cannot
// cross file systems), is flushed, fsync'ed and closed with every step checked, and only then renamed over
// PATH; rename(2) replaces PATH atomically. On any failure PATH.tmp is removed and PATH is untouched:
//   - a directory that does not exist or is not writable: the error names PATH and says why;
//   - a full disk or a file-size limit (ENOSPC, EFBIG, EDQUOT), found by fwrite, fflush, fsync or fclose;
//   - SIGINT, SIGTERM or SIGHUP while the file is being written: the handler removes PATH.tmp, says so on
//     stderr and re-raises the signal (exit status 128 + signal, as the shell expects).
// A process killed outright (SIGKILL, a crash, SIGXFSZ) cannot clean up: PATH is still intact, and the stale
// PATH.tmp it leaves is replaced by the next run. Host only (POSIX signals and fsync where available).
// A command with several outputs stages each one (StagedFile: PATH.tmp written, fsync'ed and closed) and publishes
// them together (publish_all) once every one is written, so a failure in any of them leaves every PATH as it was.
// output_path_problem() says, before any work, why PATH could not be written (an empty path, a directory, a
// missing or unwritable directory), so a command refuses a bad output before it runs rather than after.
#pragma once

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <system_error>
#include <vector>

#if defined(__unix__) || defined(__APPLE__)
#include <unistd.h>
#define CHATRL_HAVE_POSIX_IO 1
#else
#define CHATRL_HAVE_POSIX_IO 0
#endif

namespace chatrl::host_io {

namespace detail {

/// What the signal handler needs, preformatted: only async-signal-safe calls (unlink, write, signal, raise)
/// and lock-free atomics run in the handler. One slot per file being written (a command's staged outputs and
/// its streamed ones at once, from any thread).
struct PendingWrite {
  char tmp[4096];
  char message[4352];
  std::size_t message_len;
  std::atomic<int> active;  ///< 0 free, 1 claimed (being filled), 2 armed
};
inline constexpr std::size_t MAX_PENDING = 16;
inline PendingWrite pending[MAX_PENDING]{};

extern "C" inline void on_interrupt(int sig) {
  for (auto& p : pending) {
    if (p.active.load() != 2) continue;
#if CHATRL_HAVE_POSIX_IO
    ::unlink(p.tmp);
    const ssize_t n = ::write(2, p.message, p.message_len);
    (void)n;
#endif
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

/// Arms one slot for the life of one temporary file; the first live guard installs the handler and the last
/// one restores the previous dispositions. With every slot taken (more than MAX_PENDING files at once) the file
/// is written unguarded: an interrupt then leaves its PATH.tmp, as a SIGKILL would.
class InterruptGuard {
 public:
  InterruptGuard(const std::string& tmp, const std::string& program, const std::string& path) {
    const std::string msg = program + ": interrupted while writing " + path + "; removed " + tmp + ", " + path +
                            " is untouched\n";
    if (tmp.size() < sizeof pending[0].tmp && msg.size() < sizeof pending[0].message) {
      for (std::size_t k = 0; k < MAX_PENDING; ++k) {
        int expected = 0;
        if (!pending[k].active.compare_exchange_strong(expected, 1)) continue;
        std::memcpy(pending[k].tmp, tmp.c_str(), tmp.size() + 1);
        std::memcpy(pending[k].message, msg.data(), msg.size());
        pending[k].message_len = msg.size();
        pending[k].active.store(2);
        slot_ = static_cast<int>(k);
        break;
      }
    }
    const std::lock_guard<std::mutex> lock(handlers().mutex);
    if (handlers().live++ == 0)
      for (std::size_t i = 0; i < NUM_SIGNALS; ++i) handlers().old[i] = std::signal(SIGNALS[i], on_interrupt);
  }
  ~InterruptGuard() {
    if (slot_ >= 0) pending[slot_].active.store(0);
    const std::lock_guard<std::mutex> lock(handlers().mutex);
    if (--handlers().live == 0)
      for (std::size_t i = 0; i < NUM_SIGNALS; ++i)
        if (handlers().old[i] != SIG_ERR) std::signal(SIGNALS[i], handlers().old[i]);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
#if defined(SIGHUP)
  static constexpr int SIGNALS[] = {SIGINT, SIGTERM, SIGHUP};
#else
  static constexpr int SIGNALS[] = {SIGINT, SIGTERM};
#endif
  static constexpr std::size_t NUM_SIGNALS = sizeof SIGNALS / sizeof SIGNALS[0];
  using Handler = void (*)(int);
  /// The dispositions before the first live guard, restored when the last one goes.
  struct Handlers {
    std::mutex mutex;
    int live = 0;
    Handler old[NUM_SIGNALS]{};
  };
  static Handlers& handlers() {
    static Handlers h;
    return h;
  }
  int slot_ = -1;
};

/// Flushes, fsyncs and closes f; returns the first error (`err` if one came before), 0 on success.
inline int close_checked(std::FILE* f, int err) {
  if (std::fflush(f) != 0 && err == 0) err = errno;
#if CHATRL_HAVE_POSIX_IO
  if (err == 0 && ::fsync(::fileno(f)) != 0 && errno != EINVAL && errno != EROFS) err = errno;  // EINVAL: a pipe
#endif
  if (std::fclose(f) != 0 && err == 0) err = errno;
  return err;
}

}  // namespace detail

/// Why `path` cannot take an output, or "" if it can: an empty path; an existing directory, device, FIFO or socket
/// (rename(2) would replace it with a regular file); PATH.tmp in the way as a directory; a parent directory that is
/// missing, not a directory, unreachable, or not writable and searchable by this process (access(2): root passes).
/// Checked before a command runs, and again by stage_file and publish_all.
inline std::string output_path_problem(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) return "an empty output path";
  std::error_code ec;
  const fs::file_status target = fs::symlink_status(path, ec);  // a symlink itself is replaced, as rename does
  if (fs::is_directory(target)) return "is a directory, not a file";
  if (fs::exists(target) && !fs::is_regular_file(target) && !fs::is_symlink(target))
    return "not a regular file (a device, FIFO or socket)";
  if (fs::is_directory(fs::symlink_status(path + ".tmp", ec))) return path + ".tmp is a directory, in the way";
  const fs::path parent = fs::path(path).parent_path();
  const std::string dir = parent.empty() ? std::string(".") : parent.string();
  const fs::file_status d = fs::status(dir, ec);
  if (!fs::exists(d)) {
    if (ec && ec != std::errc::no_such_file_or_directory) return "cannot reach " + dir + ": " + ec.message();
    return "no such directory: " + dir;
  }
  if (!fs::is_directory(d)) return "not a directory: " + dir;
#if CHATRL_HAVE_POSIX_IO
  if (::access(dir.c_str(), W_OK | X_OK) != 0) return "cannot write in " + dir + ": " + std::strerror(errno);
#endif
  return {};
}

/// Whether two output paths name one directory entry (rename(2)'s view: the parent directories resolved, the
/// last component not followed, so a symlink and its target are two outputs).
inline bool same_output(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  const auto entry = [](const std::string& p, std::error_code& ec) {
    const fs::path abs = fs::absolute(p, ec);
    return fs::weakly_canonical(abs.parent_path(), ec) / abs.filename();
  };
  std::error_code ea, eb;
  const fs::path ca = entry(a, ea), cb = entry(b, eb);
  return !ea && !eb && ca == cb;
}

/// Whether two outputs would overwrite each other: the same file, or one is the other's PATH.tmp.
inline bool outputs_collide(const std::string& a, const std::string& b) {
  return same_output(a, b) || same_output(a + ".tmp", b) || same_output(a, b + ".tmp");
}

/// An output written in full to PATH.tmp (fsync'ed and closed) and not yet renamed over PATH. publish() renames
/// it; a StagedFile destroyed unpublished removes PATH.tmp, and PATH is untouched. Move-only.
class StagedFile {
 public:
  StagedFile() = default;
  StagedFile(std::string path, std::unique_ptr<detail::InterruptGuard> guard)
      : path_(std::move(path)), tmp_(path_ + ".tmp"), guard_(std::move(guard)) {}
  StagedFile(StagedFile&& o) noexcept
      : path_(std::move(o.path_)), tmp_(std::move(o.tmp_)), guard_(std::move(o.guard_)) {
    o.path_.clear();
  }
  StagedFile& operator=(StagedFile&& o) noexcept {
    if (this != &o) {
      discard();
      path_ = std::move(o.path_);
      tmp_ = std::move(o.tmp_);
      guard_ = std::move(o.guard_);
      o.path_.clear();
    }
    return *this;
  }
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  ~StagedFile() { discard(); }

  const std::string& path() const { return path_; }
  /// Renames PATH.tmp over PATH: "" on success, else the reason (PATH.tmp is then removed).
  std::string publish() {
    if (path_.empty()) return {};
    std::string why;
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
      why = std::string("cannot replace the file: ") + std::strerror(errno);
      std::remove(tmp_.c_str());
    }
    path_.clear();
    guard_.reset();
    return why;
  }

 private:
  void discard() {
    if (!path_.empty()) std::remove(tmp_.c_str());
    path_.clear();
    guard_.reset();
  }
  std::string path_, tmp_;
  std::unique_ptr<detail::InterruptGuard> guard_;
};

/// Writes content to path.tmp (fsync'ed, closed) and returns it staged; on failure `why` says the reason
/// (e.g. "cannot create out.hpp.tmp: Permission denied", "write failed: No space left on device (out.hpp
/// untouched)"), path.tmp is removed and the StagedFile returned is empty. `program` prefixes the interrupt message.
inline StagedFile stage_file(const std::string& path, const std::string& content, const std::string& program,
                             std::string& why) {
  why = output_path_problem(path);
  if (!why.empty()) return {};
  const std::string tmp = path + ".tmp";
  auto guard = std::make_unique<detail::InterruptGuard>(tmp, program, path);
  errno = 0;
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) {
    why = "cannot create " + tmp + ": " + std::strerror(errno);
    return {};
  }
  int err = 0;
  if (std::fwrite(content.data(), 1, content.size(), f) != content.size()) err = errno != 0 ? errno : EIO;
  err = detail::close_checked(f, err);
  if (err != 0) {
    std::remove(tmp.c_str());
    why = std::string("write failed: ") + std::strerror(err) + " (" + path + " untouched)";
    return {};
  }
  why.clear();
  return StagedFile(path, std::move(guard));
}

/// Publishes every staged file, in order: "" on success, else the reason, whose PATH goes to `failed`. First every
/// PATH is checked (output_path_problem, and no two the same file): a failure there publishes nothing and removes every
/// PATH.tmp. Past that only a rename can fail, after every file was written in full; the files after it are then
/// removed unpublished (the ones before it are already in place: rename(2) offers no transaction across files).
inline std::string publish_all(std::vector<StagedFile>& files, std::string& failed) {
  std::string why;
  for (std::size_t i = 0; i < files.size() && why.empty(); ++i) {
    const std::string& p = files[i].path();
    if (p.empty()) continue;
    why = output_path_problem(p);  // a path that became a directory (or the like) since it was staged
    for (std::size_t j = 0; j < i && why.empty(); ++j)
      if (!files[j].path().empty() && outputs_collide(files[j].path(), p))
        why = "named twice as an output (or as one's PATH.tmp)";
    if (!why.empty()) failed = p;
  }
  if (!why.empty()) {
    files.clear();
    return why;
  }
  for (StagedFile& f : files) {
    if (!why.empty()) {
      f = StagedFile{};
      continue;
    }
    const std::string path = f.path();
    why = f.publish();
    if (!why.empty()) failed = path;
  }
  files.clear();
  return why;
}

/// Writes content to path through path.tmp and a rename. Returns "" on success, otherwise the reason
/// (e.g. "cannot create out.hpp.tmp: Permission denied", "write failed: No space left on device"); path is
/// then untouched and path.tmp removed. `program` prefixes the interrupt message.
inline std::string write_file_atomic(const std::string& path, const std::string& content,
                                     const std::string& program) {
  std::string why;
  StagedFile f = stage_file(path, content, program, why);
  if (!why.empty()) return why;
  return f.publish();
}

}  // namespace chatrl::host_io
