// SPDX-License-Identifier: MIT
// Fuzz target: arbitrary bytes split at NUL into argv for chat-bench's argument parser (bench/cli.hpp).
// Every input either parses or raises UsageError with a message; integers and reals are range-checked.
#include "cli.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> words(1, "chat-bench");
  std::string cur;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      words.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(static_cast<char>(data[i]));
    }
  }
  words.push_back(cur);
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  try {
    chatrl::bench::Args args(static_cast<int>(argv.size()), argv.data(), 1, {"json", "help"});
    const auto n = args.integer("episodes", 10, 1, 1000);
    if (n < 1 || n > 1000) __builtin_trap();
    const double x = args.real("alpha", 0.5, 0.0, 1.0);
    if (!(x >= 0.0 && x <= 1.0)) __builtin_trap();
    (void)args.choice("scalar", "fixed", {"fixed", "float"});
    (void)args.flag("json");
    args.reject_unused();
  } catch (const chatrl::bench::UsageError& e) {
    if (std::string(e.what()).empty()) __builtin_trap();
  }
  return 0;
}
