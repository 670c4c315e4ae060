// SPDX-License-Identifier: MIT
// Fuzz target: arbitrary bytes as a demonstration file for chat-train's CSV and ARFF readers (the first byte
// picks the format). Every input either reads, with rows x features values all finite and actions in range,
// or raises chat_train::Error with a "file:line:col: error:" message; nothing else may escape or crash.
#include "chat-train/demo.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool arff = (data[0] & 1) != 0;
  static const std::string base = "/tmp/chatrl_fuzz_demo_" + std::to_string(getpid());
  const std::string path = base + (arff ? ".arff" : ".csv");
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data + 1, 1, size - 1, f);
  std::fclose(f);
  try {
    const chat_train::Demo d = chat_train::read_demo(path);
    if (d.x.size() != d.rows() * d.num_features()) __builtin_trap();
    for (double v : d.x)
      if (!std::isfinite(v)) __builtin_trap();
    for (int a : d.action)
      if (a < 0 || static_cast<std::size_t>(a) >= d.num_actions) __builtin_trap();
  } catch (const chat_train::Error& e) {
    if (std::string(e.what()).find("error:") == std::string::npos) __builtin_trap();
  }
  return 0;
}
