// SPDX-License-Identifier: MIT
// io.hpp: chat-bench's file output (host only). write_file_atomic is chat-train's atomic writer
// (chatrl/train/atomic_file.hpp: PATH.tmp, fsync, rename; cleanup on SIGINT/SIGTERM), so an interrupted or
// failed run never leaves a partial file nor clobbers the old one; failures throw UsageError naming the file
// (main prints one line and exits with 2).
#pragma once

#include "cli.hpp"

#include "chatrl/train/atomic_file.hpp"

#include <string>

namespace chatrl::bench {

inline void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string why = chatrl::host_io::write_file_atomic(path, content, "chat-bench");
  if (!why.empty()) throw UsageError(path + ": error: " + why);
}

}  // namespace chatrl::bench
