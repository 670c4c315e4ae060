// SPDX-License-Identifier: MIT
// memcpy_riscv.c: memcpy for the RV32 builds, in place of picolibc's. picolibc's (built for size) copies one byte
// at a time, 6 instructions a byte, and GCC at -Os copies every struct of 12 bytes or more with a call to memcpy:
// that was 11.6 % of keepaway-demo's instructions on RV32. This one copies 32-bit words when both pointers are
// word-aligned (every struct chatrl copies is), then the bytes left: about 1.5 instructions a byte. The same
// bytes as any memcpy, so the output is unchanged. Arm's newlib memcpy is word-wise already and is kept there.
// Compiled with -fno-tree-loop-distribute-patterns (port/CMakeLists.txt): GCC must not turn these loops back into
// a call to memcpy.
#include <stddef.h>
#include <stdint.h>

typedef uint32_t __attribute__((may_alias)) chatrl_word;  // a word view of any object's bytes

void* memcpy(void* restrict dst, const void* restrict src, size_t n) {
  unsigned char* d = dst;
  const unsigned char* s = src;
  if ((((uintptr_t)d | (uintptr_t)s) & 3u) == 0) {
    chatrl_word* dw = (chatrl_word*)dst;
    const chatrl_word* sw = (const chatrl_word*)src;
    for (; n >= 4; n -= 4) *dw++ = *sw++;
    d = (unsigned char*)dw;
    s = (const unsigned char*)sw;
  }
  while (n != 0) {
    *d++ = *s++;
    --n;
  }
  return dst;
}
