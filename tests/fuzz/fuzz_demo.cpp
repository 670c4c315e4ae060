// SPDX-License-Identifier: MIT
// Fuzz target: arbitrary bytes as a file for chat-train's readers: the first byte picks CSV (0), ARFF (1) or a
// `play --keys` file (2: Keepaway keys, 3: Mario keys). Every input either reads (demonstrations: rows x
// features values all finite and actions in range; keys: every key valid) or raises chat_train::Error with a
// "file:line:col: error:" message; nothing else may escape or crash.
#include "chat-train/play_cmd.hpp"
#include "chatrl/train/demo.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool arff = (data[0] & 1) != 0, keys = (data[0] & 2) != 0;
  static const std::string base = "/tmp/chatrl_fuzz_demo_" + std::to_string(getpid());
  const std::string path = base + (keys ? ".keys" : arff ? ".arff" : ".csv");
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data + 1, 1, size - 1, f);
  std::fclose(f);
  try {
    if (keys) {
      const char* valid = arff ? chat_train::play::MARIO_KEYS : chat_train::play::KEEPAWAY_KEYS;
      std::size_t lines = 0;
      for (const auto& k : chat_train::play::read_keys(path, valid, arff ? "mario" : "keepaway", lines))
        if (std::strchr(valid, k.key) == nullptr || k.line == 0 || k.line > lines) __builtin_trap();
      return 0;
    }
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
