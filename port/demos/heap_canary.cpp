// SPDX-License-Identifier: MIT
// heap_canary.cpp: a program that must NOT link on the MCU. It allocates with operator new and malloc, so the
// heap-free link (--wrap=malloc,... with no wrappers, see port/CMakeLists.txt) has to fail with "undefined
// reference to `__wrap_malloc'"; the heap-link-fails test builds it and requires exactly that error. If this
// ever links, the check that keeps the agent allocation-free has silently stopped working.
#include <chatrl/port/io.hpp>

#include <cstdlib>

int main() {
  int* boxed = new int(7);
  void* raw = std::malloc(16);
  const int status = (*boxed == 7 && raw != nullptr) ? 0 : 1;
  std::free(raw);
  delete boxed;
  return status;
}
