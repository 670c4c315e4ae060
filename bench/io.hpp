// SPDX-License-Identifier: MIT
// io.hpp: chat-bench's file output (host only). write_file_atomic writes PATH.tmp and renames it over PATH,
// so an interrupted or failed run never leaves a partial file nor clobbers the old one; failures throw
// UsageError naming the file (main prints one line and exits with 2).
#pragma once

#include "cli.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

namespace chatrl::bench {

inline void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) throw UsageError(path + ": error: cannot write: " + std::strerror(errno));
  const bool wrote = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const int write_errno = errno;
  const bool flushed = std::fflush(f) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!wrote || !flushed || !closed) {
    std::remove(tmp.c_str());
    throw UsageError(path + ": error: write failed: " + std::strerror(wrote ? errno : write_errno));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw UsageError(path + ": error: cannot replace: " + std::strerror(e));
  }
}

}  // namespace chatrl::bench
