// SPDX-License-Identifier: MIT
// chat-train: the host tool that turns demonstrations into confidence models for chatrl (issues #6, #7).
// All of it lives in headers (cli.hpp and what it includes) so the tests run the same code in-process.
#include "cli.hpp"

#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  return chat_train::run(args, std::cout, std::cerr);
}
