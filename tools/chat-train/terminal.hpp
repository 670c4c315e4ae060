// SPDX-License-Identifier: MIT
// terminal.hpp: single key presses from an interactive terminal for `chat-train play`: raw mode (no line
// buffering, no echo, no signals: Ctrl-C arrives as a key) for the lifetime of a RawTerminal, restored by the
// destructor. POSIX termios where the platform has it; elsewhere RawTerminal::available() is false and play
// needs --keys. This is the only platform-specific code of chat-train (an OS interface, not a library). Host-only.
#pragma once

#if defined(__has_include)
#if __has_include(<termios.h>) && __has_include(<unistd.h>) && __has_include(<poll.h>)
#define CHAT_TRAIN_HAVE_TERMIOS 1
#endif
#endif

#ifdef CHAT_TRAIN_HAVE_TERMIOS
#include <poll.h>
#include <termios.h>
#include <unistd.h>
#endif

namespace chat_train {

class RawTerminal {
 public:
  RawTerminal() {
#ifdef CHAT_TRAIN_HAVE_TERMIOS
    if (isatty(STDIN_FILENO) == 0 || tcgetattr(STDIN_FILENO, &old_) != 0) return;
    termios raw = old_;
    raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO | ISIG);
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    ok_ = tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
#endif
  }
  ~RawTerminal() {
#ifdef CHAT_TRAIN_HAVE_TERMIOS
    if (ok_) tcsetattr(STDIN_FILENO, TCSANOW, &old_);
#endif
  }
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;

  /// True when stdin is a terminal now in raw mode.
  bool available() const { return ok_; }

  /// The next key if one is waiting, else -1 (never blocks).
  int poll_key() {
#ifdef CHAT_TRAIN_HAVE_TERMIOS
    unsigned char c = 0;
    if (ok_ && read(STDIN_FILENO, &c, 1) == 1) return c;
#endif
    return -1;
  }
  /// Blocks until a key arrives; -1 at the end of input.
  int wait_key() {
#ifdef CHAT_TRAIN_HAVE_TERMIOS
    while (ok_) {
      pollfd p{STDIN_FILENO, POLLIN, 0};
      if (poll(&p, 1, -1) < 0) return -1;
      unsigned char c = 0;
      const auto n = read(STDIN_FILENO, &c, 1);
      if (n == 1) return c;
      if (n == 0 && (p.revents & (POLLHUP | POLLERR)) != 0) return -1;
    }
#endif
    return -1;
  }

 private:
#ifdef CHAT_TRAIN_HAVE_TERMIOS
  termios old_{};
#endif
  bool ok_ = false;
};

}  // namespace chat_train
