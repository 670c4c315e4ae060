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
#pragma once

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>

#if defined(__unix__) || defined(__APPLE__)
#include <unistd.h>
#define CHATRL_HAVE_POSIX_IO 1
#else
#define CHATRL_HAVE_POSIX_IO 0
#endif

namespace chatrl::host_io {

namespace detail {

/// What the signal handler needs, preformatted: only async-signal-safe calls (unlink, write, signal, raise)
/// run in the handler.
struct PendingWrite {
  char tmp[4096];
  char message[4352];
  std::size_t message_len;
  volatile std::sig_atomic_t active;
};
inline PendingWrite pending{};

extern "C" inline void on_interrupt(int sig) {
  if (pending.active != 0) {
#if CHATRL_HAVE_POSIX_IO
    ::unlink(pending.tmp);
    const ssize_t n = ::write(2, pending.message, pending.message_len);
    (void)n;
#endif
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

/// Installs the handler for the duration of one write and restores the previous dispositions.
class InterruptGuard {
 public:
  InterruptGuard(const std::string& tmp, const std::string& program, const std::string& path) {
    const std::string msg = program + ": interrupted while writing " + path + "; removed " + tmp + ", " + path +
                            " is untouched\n";
    if (tmp.size() < sizeof pending.tmp && msg.size() < sizeof pending.message) {
      std::memcpy(pending.tmp, tmp.c_str(), tmp.size() + 1);
      std::memcpy(pending.message, msg.data(), msg.size());
      pending.message_len = msg.size();
      pending.active = 1;
    }
    for (std::size_t i = 0; i < NUM_SIGNALS; ++i) old_[i] = std::signal(SIGNALS[i], on_interrupt);
  }
  ~InterruptGuard() {
    for (std::size_t i = 0; i < NUM_SIGNALS; ++i)
      if (old_[i] != SIG_ERR) std::signal(SIGNALS[i], old_[i]);
    pending.active = 0;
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
  Handler old_[NUM_SIGNALS]{};
};

}  // namespace detail

/// Writes content to path through path.tmp and a rename. Returns "" on success, otherwise the reason
/// (e.g. "cannot create out.hpp.tmp: Permission denied", "write failed: No space left on device"); path is
/// then untouched and path.tmp removed. `program` prefixes the interrupt message.
inline std::string write_file_atomic(const std::string& path, const std::string& content,
                                     const std::string& program) {
  const std::string tmp = path + ".tmp";
  detail::InterruptGuard guard(tmp, program, path);
  errno = 0;
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) return "cannot create " + tmp + ": " + std::strerror(errno);
  int err = 0;
  if (std::fwrite(content.data(), 1, content.size(), f) != content.size()) err = errno != 0 ? errno : EIO;
  if (std::fflush(f) != 0 && err == 0) err = errno;
#if CHATRL_HAVE_POSIX_IO
  if (err == 0 && ::fsync(::fileno(f)) != 0 && errno != EINVAL && errno != EROFS) err = errno;  // EINVAL: a pipe
#endif
  if (std::fclose(f) != 0 && err == 0) err = errno;
  if (err != 0) {
    std::remove(tmp.c_str());
    return std::string("write failed: ") + std::strerror(err) + " (" + path + " untouched)";
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    err = errno;
    std::remove(tmp.c_str());
    return std::string("cannot replace the file: ") + std::strerror(err);
  }
  return {};
}

}  // namespace chatrl::host_io
