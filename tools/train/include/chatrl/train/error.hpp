// SPDX-License-Identifier: MIT
// error.hpp: the one error type of chat-train and chatrl::train. Every bad input becomes one compiler-style line,
// `file:line:col: error: message`, printed by main, which exits with status 2 (STYLE.md section 4).
// Host-only: exceptions stop in the program (chat-train's cli.hpp run(), chat-bench's main).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace chat_train {

/// Exit status for bad input (files, options); 0 is success, 1 an internal failure.
inline constexpr int EXIT_BAD_INPUT = 2;

class Error : public std::runtime_error {
 public:
  /// A located error: `file:line:col: error: what`. Lines and columns count from 1.
  Error(const std::string& file, std::size_t line, std::size_t col, const std::string& what)
      : std::runtime_error(file + ":" + std::to_string(line) + ":" + std::to_string(col) + ": error: " + what) {}
  /// An error with no position (a command-line option): `chat-train: error: what`.
  explicit Error(const std::string& what) : std::runtime_error("chat-train: error: " + what) {}
};

}  // namespace chat_train
