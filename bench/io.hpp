// SPDX-License-Identifier: MIT
// io.hpp: chat-bench's file output (host only). write_file_atomic is chat-train's atomic writer
// (chatrl/train/atomic_file.hpp: PATH.tmp, fsync, rename; cleanup on SIGINT/SIGTERM), so an interrupted or
// failed run never leaves a partial file nor clobbers the old one; failures throw UsageError naming the file
// (main prints one line and exits with 2). A command with several outputs writes them through OutputFiles, so that
// none is replaced unless all were written.
#pragma once

#include "cli.hpp"

#include "chatrl/train/atomic_file.hpp"

#include <string>
#include <utility>
#include <vector>

namespace chatrl::bench {

inline void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string why = chatrl::host_io::write_file_atomic(path, content, "chat-bench");
  if (!why.empty()) throw UsageError(path + ": error: " + why);
}

/// A command's output files, published together. add() writes one to PATH.tmp at once (a failure throws
/// UsageError naming the file, and the files staged before it are removed), adopt() takes a streamed file
/// already staged (a game log), commit() renames them all into place. No PATH changes until every output is
/// written in full; an OutputFiles destroyed uncommitted (an exception on the way) removes its temporary files.
class OutputFiles {
 public:
  void add(const std::string& path, const std::string& content) {
    std::string why;
    chatrl::host_io::StagedFile f = chatrl::host_io::stage_file(path, content, "chat-bench", why);
    if (!why.empty()) {
      files_.clear();
      throw UsageError(path + ": error: " + why);
    }
    files_.push_back(std::move(f));
  }
  void adopt(chatrl::host_io::StagedFile f) { files_.push_back(std::move(f)); }
  void commit() {
    std::string failed;
    const std::string why = chatrl::host_io::publish_all(files_, failed);
    if (!why.empty()) throw UsageError(failed + ": error: " + why);
  }

 private:
  std::vector<chatrl::host_io::StagedFile> files_;
};

}  // namespace chatrl::bench
