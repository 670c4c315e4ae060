// SPDX-License-Identifier: MIT
// hello.cpp: the port smoke test. Prints text and 64-bit integers (at their limits and at the 32-bit boundary
// where format_uint switches from hardware division to 16-bit-limb long division) through chatrl::port, checks
// each formatted number against its expected text, and returns 1 on any mismatch, 0 otherwise. So the
// host-vs-QEMU diff checks the console path and the exit status, and the self-check catches a formatting bug
// both targets would share. Its size minus chatrl-empty's is the cost of write() and the formatting helpers.
#include <chatrl/port/io.hpp>

#include <cstdint>
#include <limits>

namespace {

struct Case {
  std::int64_t value;
  const char* text;
};

// The signed cases go through format_int; the unsigned maximum is checked separately.
constexpr Case CASES[] = {
    {0, "0"},
    {-1, "-1"},
    {9, "9"},
    {10, "10"},
    {4294967295LL, "4294967295"},
    {4294967296LL, "4294967296"},
    {-4294967296LL, "-4294967296"},
    {1000000000000000000LL, "1000000000000000000"},
    {std::numeric_limits<std::int64_t>::max(), "9223372036854775807"},
    {std::numeric_limits<std::int64_t>::min(), "-9223372036854775808"},
};

bool same(const char* a, std::size_t n, const char* b) noexcept {
  for (std::size_t i = 0; i < n; ++i)
    if (b[i] != a[i]) return false;
  return b[n] == '\0';
}

}  // namespace

int main() {
  using chatrl::port::Line;
  chatrl::port::print("hello from chatrl::port\n");
  int failures = 0;
  for (const Case& c : CASES) {
    char digits[chatrl::port::MAX_DECIMAL_DIGITS] = {};
    const std::size_t n = chatrl::port::format_int(c.value, digits);
    const bool ok = same(digits, n, c.text);
    failures += ok ? 0 : 1;
    Line{}.text("int ").sint(c.value).text(ok ? " ok" : " MISMATCH, expected ").text(ok ? "" : c.text).end();
  }
  char digits[chatrl::port::MAX_DECIMAL_DIGITS] = {};
  const std::size_t n = chatrl::port::format_uint(std::numeric_limits<std::uint64_t>::max(), digits);
  const bool ok = same(digits, n, "18446744073709551615");
  failures += ok ? 0 : 1;
  Line{}.text("uint ").uint(std::numeric_limits<std::uint64_t>::max()).text(ok ? " ok" : " MISMATCH").end();
  chatrl::port::print_uint(42U);
  chatrl::port::print(" ");
  chatrl::port::print_int(-42);
  chatrl::port::print("\n");
  Line{}.text("failures ").sint(failures).end();
  return failures == 0 ? 0 : 1;
}
