// SPDX-License-Identifier: MIT
// tools_test_util.hpp: helpers shared by the chat-train tests: fixture paths (found from this file's location,
// so the tests run from any directory), a per-test scratch directory, whole-file reads, in-process runs.
#pragma once

#include "chat-train/cli.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace tools_test {

inline std::string data_dir() {
  return (std::filesystem::path(__FILE__).parent_path() / "data").string();
}
inline std::string data(const std::string& rel) { return data_dir() + "/" + rel; }

/// A fresh directory under the system temp directory, removed by the destructor.
struct Scratch {
  std::filesystem::path dir;
  explicit Scratch(const std::string& tag) {
    dir = std::filesystem::temp_directory_path() /
          ("chatrl-tools-" + tag + "-" + std::to_string(std::hash<std::string>{}(data_dir())));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  std::string path(const std::string& name) const { return (dir / name).string(); }
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
inline void spit(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

struct RunResult {
  int status = -1;
  std::string out, err;
};
inline RunResult run(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  RunResult r;
  r.status = chat_train::run(args, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

}  // namespace tools_test
