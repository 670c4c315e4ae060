// SPDX-License-Identifier: MIT
// extract.cpp: writes every README code block marked `<!-- readme-example: NAME -->` (the fenced block right after
// the marker) to DIR/NAME, byte for byte, so the README's "Your own task" is compiled and run exactly as shown.
// Usage: readme-extract README.md DIR NAME...; exits 2 with a located message if a named block is missing.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: readme-extract README.md DIR NAME...\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::cerr << argv[1] << ": error: cannot open\n";
    return 2;
  }
  std::map<std::string, std::string> blocks;
  const std::string marker = "<!-- readme-example: ";
  std::string line, name;
  bool inside = false;
  std::string body;
  while (std::getline(in, line)) {
    if (inside) {
      if (line.rfind("```", 0) == 0) {
        blocks[name] = body;
        inside = false;
        name.clear();
      } else {
        body += line + "\n";
      }
    } else if (line.rfind(marker, 0) == 0) {
      name = line.substr(marker.size(), line.find(" -->") - marker.size());
    } else if (!name.empty() && line.rfind("```", 0) == 0) {
      inside = true;
      body.clear();
    }
  }
  if (inside) {
    std::cerr << argv[1] << ": error: the block marked '" << marker << name << " -->' has no closing fence\n";
    return 2;
  }
  for (int i = 3; i < argc; ++i) {
    const auto it = blocks.find(argv[i]);
    if (it == blocks.end()) {
      std::cerr << argv[1] << ": error: no block marked '" << marker << argv[i] << " -->'\n";
      return 2;
    }
    const std::string path = std::string(argv[2]) + "/" + argv[i];
    std::ifstream old(path);
    std::stringstream was;
    was << old.rdbuf();
    if (old && was.str() == it->second) continue;  // unchanged: keep its time stamp, no rebuild
    {  // through path.tmp and a rename: a half-written source never reaches the compiler
      std::ofstream out(path + ".tmp");
      out << it->second;
      out.close();
      if (!out || std::rename((path + ".tmp").c_str(), path.c_str()) != 0) {
        std::cerr << path << ": error: cannot write\n";
        std::remove((path + ".tmp").c_str());
        return 2;
      }
    }
  }
  return 0;
}
