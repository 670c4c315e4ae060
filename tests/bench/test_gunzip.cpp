// SPDX-License-Identifier: MIT
// Tests for bench/gunzip.hpp, chat-bench's gzip (RFC 1952) and DEFLATE (RFC 1951) decoder:
//   - files made by gzip 1.12 (tests/bench/data/gzip/README.md) decode to their originals byte for byte: -1 and
//     -9 (dynamic blocks), a tiny input (fixed), random bytes (stored), an empty input, two members, FNAME or not;
//   - streams written here bit by bit, from a reference expansion: random mixes of stored, fixed and dynamic
//     blocks over random complete codes up to 15 bits (both table levels), every header flag;
//   - hostile input: every prefix, every bit flip of a small file, bad CRC and ISIZE, bad magic and method,
//     block type 3, over-subscribed and incomplete codes, reserved symbols, distances past the start; each
//     gives its one-line message, and never a crash (the suite also runs under ASan and UBSan);
//   - when the shared data folder is there, the real server's hold log (12 MB of text).
#include "gunzip.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using chatrl::bench::gunzip;
using chatrl::bench::UsageError;
namespace gz = chatrl::bench::detail;

std::string fixture(const std::string& name) {
  return (std::filesystem::path(__FILE__).parent_path() / "data" / "gzip" / name).string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in.good());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string E = "t.gz: error: ";

/// The message gunzip throws for `bytes` (named t.gz), or "no error".
std::string error_of(const std::string& bytes) {
  try {
    gunzip(bytes, "t.gz");
  } catch (const UsageError& e) {
    return e.what();
  }
  return "no error";
}

std::uint32_t crc_of(const std::string& s) {
  return gz::crc32(0, reinterpret_cast<const unsigned char*>(s.data()), s.size());
}

std::string le32(std::uint32_t v) {
  std::string s;
  for (int i = 0; i < 4; ++i) s += static_cast<char>((v >> (8 * i)) & 0xFFU);
  return s;
}

/// A gzip member around a raw DEFLATE stream: the 10-byte header gzip -n writes, then CRC-32 and ISIZE of `plain`.
std::string member(const std::string& deflate, const std::string& plain) {
  return std::string("\x1f\x8b\x08\x00\x00\x00\x00\x00\x00\x03", 10) + deflate + le32(crc_of(plain)) +
         le32(static_cast<std::uint32_t>(plain.size()));
}

/// Deterministic SplitMix64, so a failing case prints a seed that reproduces it on every standard library.
struct Rng {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }
};

/// DEFLATE's bit order: numbers least significant bit first, Huffman codes most significant bit first.
struct BitWriter {
  std::string bytes;
  unsigned used = 0;  // bits used in the last byte; 0: start a new one
  void put(std::uint32_t value, unsigned n) {
    for (unsigned i = 0; i < n; ++i) {
      if (used == 0) bytes.push_back('\0');
      if (((value >> i) & 1U) != 0)
        bytes.back() = static_cast<char>(static_cast<unsigned char>(bytes.back()) | (1U << used));
      used = (used + 1) & 7U;
    }
  }
  void put_code(std::uint32_t code, unsigned len) {
    for (unsigned i = len; i-- > 0;) put((code >> i) & 1U, 1);
  }
  void align() { used = 0; }
};

/// RFC 1951 3.2.2's canonical codes for `lens`.
std::vector<std::uint32_t> canonical_codes(const std::vector<unsigned>& lens) {
  std::vector<std::uint32_t> bl_count(16, 0), next_code(16, 0), codes(lens.size(), 0);
  for (unsigned l : lens) ++bl_count[l];
  bl_count[0] = 0;
  std::uint32_t code = 0;
  for (std::size_t bits = 1; bits < 16; ++bits) {
    code = (code + bl_count[bits - 1]) << 1;
    next_code[bits] = code;
  }
  for (std::size_t s = 0; s < lens.size(); ++s)
    if (lens[s] != 0) codes[s] = next_code[lens[s]]++;
  return codes;
}

/// One Huffman code, for writing symbols.
struct Code {
  std::vector<unsigned> lens;
  std::vector<std::uint32_t> codes;
  explicit Code(std::vector<unsigned> l) : lens(std::move(l)), codes(canonical_codes(lens)) {}
  void put(BitWriter& w, std::size_t symbol) const {
    REQUIRE(lens[symbol] != 0);
    w.put_code(codes[symbol], lens[symbol]);
  }
};

Code fixed_litlen() {
  std::vector<unsigned> l(288, 8);
  std::fill(l.begin() + 144, l.begin() + 256, 9U);
  std::fill(l.begin() + 256, l.begin() + 280, 7U);
  return Code(l);
}
Code fixed_dist() { return Code(std::vector<unsigned>(32, 5)); }

/// A dynamic block's header (RFC 1951 3.2.7) with HCLEN = 19 and a flat code-length code: lengths 0..15 get
/// 4 bits each, so symbol s is the code s; 16, 17 and 18 are unused.
void dynamic_header(BitWriter& w, bool final_block, const std::vector<unsigned>& lit,
                    const std::vector<unsigned>& dist) {
  static const unsigned ORDER[19] = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};
  w.put(final_block ? 1 : 0, 1);
  w.put(2, 2);
  w.put(static_cast<std::uint32_t>(lit.size() - 257), 5);
  w.put(static_cast<std::uint32_t>(dist.size() - 1), 5);
  w.put(19 - 4, 4);
  for (unsigned s : ORDER) w.put(s < 16 ? 4 : 0, 3);
  for (unsigned l : lit) w.put_code(l, 4);
  for (unsigned l : dist) w.put_code(l, 4);
}

// RFC 1951 3.2.5, written out again here so the encoder does not share the decoder's tables.
const unsigned LEN_BASE[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                               31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
const unsigned LEN_EXTRA[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
const unsigned DIST_BASE[30] = {1,   2,   3,   4,   5,   7,    9,    13,   17,   25,   33,   49,   65,    97,    129,
                                193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
const unsigned DIST_EXTRA[30] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                 6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};

void put_match(BitWriter& w, const Code& lit, const Code& dist, unsigned length, unsigned distance) {
  unsigned i = 28;
  if (length != 258)
    for (i = 0; i + 1 < 28 && LEN_BASE[i + 1] <= length; ++i) {
    }
  lit.put(w, 257 + i);
  w.put(length - LEN_BASE[i], LEN_EXTRA[i]);
  unsigned j = 0;
  for (; j + 1 < 30 && DIST_BASE[j + 1] <= distance; ++j) {
  }
  dist.put(w, j);
  w.put(distance - DIST_BASE[j], DIST_EXTRA[j]);
}

/// Random complete code lengths for `num` symbols, none over 15 bits: split leaves of a two-leaf tree until there
/// are `num`, then shuffle. `deep` splits the newest leaf half the time, which drives codes to 15 bits.
std::vector<unsigned> random_complete_lengths(Rng& rng, std::size_t num, bool deep) {
  std::vector<unsigned> leaves = {1, 1};
  while (leaves.size() < num) {
    const std::size_t i = deep && rng.below(2) == 0 ? leaves.size() - 1 : rng.below(leaves.size());
    if (leaves[i] >= 15) continue;
    ++leaves[i];
    leaves.push_back(leaves[i]);
  }
  for (std::size_t i = leaves.size() - 1; i > 0; --i) std::swap(leaves[i], leaves[rng.below(i + 1)]);
  return leaves;
}

struct Stream {
  std::string gz, plain;
};

/// A random gzip member: 1 to 6 blocks, each stored, fixed or dynamic (a random complete code), of literals and
/// matches of every length and of distances both short (overlapping copies) and up to 32768 back, across blocks.
Stream random_stream(std::uint64_t seed) {
  Rng rng{seed};
  BitWriter w;
  std::string ref;
  const std::size_t blocks = 1 + rng.below(6);
  for (std::size_t b = 0; b < blocks; ++b) {
    const bool final_block = b + 1 == blocks;
    const std::size_t type = rng.below(3);
    if (type == 0) {
      w.put(final_block ? 1 : 0, 1);
      w.put(0, 2);
      w.align();
      const auto len = static_cast<std::uint32_t>(rng.below(4) == 0 ? 0 : rng.below(2000));
      w.put(len, 16);
      w.put(~len & 0xFFFFU, 16);
      for (std::uint32_t i = 0; i < len; ++i) {
        const auto c = static_cast<std::uint32_t>(rng.below(256));
        w.put(c, 8);
        ref += static_cast<char>(c);
      }
      continue;
    }
    const bool deep = rng.below(2) == 0;
    const Code lit = type == 1 ? fixed_litlen() : Code(random_complete_lengths(rng, 286, deep));
    const Code dist = type == 1 ? fixed_dist() : Code(random_complete_lengths(rng, 30, deep));
    if (type == 1) {
      w.put(final_block ? 1 : 0, 1);
      w.put(1, 2);
    } else {
      dynamic_header(w, final_block, lit.lens, dist.lens);
    }
    const std::size_t symbols = rng.below(1500);
    for (std::size_t k = 0; k < symbols; ++k) {
      if (ref.empty() || rng.below(3) == 0) {
        const std::size_t c = rng.below(2) == 0 ? 'a' + rng.below(4) : rng.below(256);
        lit.put(w, c);
        ref += static_cast<char>(c);
        continue;
      }
      const auto length = static_cast<unsigned>(rng.below(8) == 0 ? 3 + rng.below(256) : 3 + rng.below(20));
      const std::size_t reach = std::min<std::size_t>(ref.size(), rng.below(2) == 0 ? 16 : 32768);
      const auto distance = static_cast<unsigned>(1 + rng.below(reach));
      put_match(w, lit, dist, length, distance);
      for (unsigned i = 0; i < length; ++i) ref += ref[ref.size() - distance];
    }
    lit.put(w, 256);
  }
  return {member(w.bytes, ref), ref};
}

/// The type (BTYPE) of a gzip -n or gzip file's first block.
unsigned first_block_type(const std::string& file) {
  std::size_t p = 10;
  if ((static_cast<unsigned char>(file[3]) & 0x08U) != 0) p = file.find('\0', p) + 1;  // FNAME
  return (static_cast<unsigned char>(file.at(p)) >> 1) & 3U;
}

/// `gz_n` (a gzip -n file: 10-byte header, no flags) with FLG set to `flags` and the fields it names added.
std::string with_header_fields(const std::string& gz_n, unsigned flags) {
  std::string h = gz_n.substr(0, 10);
  h[3] = static_cast<char>(flags);
  if ((flags & 0x04U) != 0) h += std::string{'\x06', '\x00', 'A', 'B', '\x02', '\x00', 'x', 'y'};  // XLEN 6
  if ((flags & 0x08U) != 0) h += std::string("named.txt\0", 10);
  if ((flags & 0x10U) != 0) h += std::string("a comment\0", 10);
  if ((flags & 0x02U) != 0) {  // FHCRC: the low 16 bits of the CRC-32 of the header so far
    const std::uint32_t crc16 = crc_of(h) & 0xFFFFU;
    h += static_cast<char>(crc16 & 0xFFU);
    h += static_cast<char>(crc16 >> 8);
  }
  return h + gz_n.substr(10);
}

/// The shared data folder ($CHATRL_KEEPAWAY_REAL, or ../shared/data/keepaway-real beside the repository), or "".
std::string real_dir() {
  if (const char* env = std::getenv("CHATRL_KEEPAWAY_REAL")) return env;
  const auto d =
      std::filesystem::path(__FILE__).parent_path() / ".." / ".." / ".." / "shared" / "data" / "keepaway-real";
  return std::filesystem::exists(d) ? d.string() : std::string();
}

}  // namespace

TEST_CASE("gunzip: CRC-32 gives the standard check value, in one call or in pieces", "[gunzip]") {
  const std::string s = "123456789";
  CHECK(crc_of(s) == 0xCBF43926U);  // the CRC-32/ISO-HDLC check value, as zlib's crc32 gives it
  CHECK(crc_of("") == 0U);
  const std::string long_text(1000, 'k');
  for (std::size_t cut : {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{8}, std::size_t{500}}) {
    CAPTURE(cut);
    const auto* p = reinterpret_cast<const unsigned char*>(long_text.data());
    CHECK(gz::crc32(gz::crc32(0, p, cut), p + cut, long_text.size() - cut) == crc_of(long_text));
  }
}

TEST_CASE("gunzip: the table builder decodes RFC 1951's example code (3.2.2)", "[gunzip]") {
  // ABCDEFGH with lengths (3, 3, 3, 3, 3, 2, 4, 4) get 010 011 100 101 110 00 1110 1111.
  const std::uint8_t lens[8] = {3, 3, 3, 3, 3, 2, 4, 4};
  const std::uint32_t codes[8] = {0x2, 0x3, 0x4, 0x5, 0x6, 0x0, 0xE, 0xF};
  std::uint32_t symbols[8];
  for (std::uint32_t s = 0; s < 8; ++s) symbols[s] = gz::huff_entry(gz::KIND_LITERAL, 'A' + s, 0, 0);
  for (unsigned root : {2U, 3U, 4U, 7U}) {  // 2 and 3: the longer codes go through subtables
    CAPTURE(root);
    std::vector<std::uint32_t> table(gz::LITLEN_TABLE_SIZE);
    REQUIRE(gz::build_huffman_table(lens, 8, symbols, root, {}, table.data()));
    for (std::uint32_t s = 0; s < 8; ++s) {
      CAPTURE(s);
      std::uint32_t reversed = 0;  // the reader sees the code's first bit first
      for (unsigned i = 0; i < lens[s]; ++i) reversed |= ((codes[s] >> i) & 1U) << (lens[s] - 1 - i);
      for (std::uint32_t above = 0; above < 4; ++above) {  // bits after the code do not matter
        const std::uint64_t bits = reversed | std::uint64_t{above} << lens[s];
        std::uint32_t e = table[bits & ((1U << root) - 1)];
        if (gz::entry_kind(e) == gz::KIND_SUBTABLE)
          e = table[gz::entry_value(e) + ((bits >> root) & ((1U << gz::entry_extra(e)) - 1))];
        CHECK(gz::entry_value(e) == 'A' + s);
        CHECK(gz::entry_len(e) == lens[s]);
      }
    }
  }
}

TEST_CASE("gunzip: files made by gzip decode to their originals", "[gunzip]") {
  struct Case {
    const char* gz;
    const char* plain;
    unsigned first_block;  // BTYPE: 0 stored, 1 fixed, 2 dynamic
  };
  const Case c = GENERATE(Case{"text-1.gz", "text.txt", 2}, Case{"text-9.gz", "text.txt", 2},
                          Case{"tiny.gz", "tiny.txt", 1}, Case{"random.gz", "random.bin", 0},
                          Case{"empty.gz", "empty.txt", 1}, Case{"two-members.gz", "two-members.txt", 1},
                          Case{"named.gz", "named.txt", 2}, Case{"unnamed.gz", "named.txt", 2});
  CAPTURE(c.gz);
  const std::string file = slurp(fixture(c.gz));
  CHECK(chatrl::bench::is_gzip(file));
  CHECK(first_block_type(file) == c.first_block);  // the fixture tests the block type it is meant to
  CHECK(gunzip(file, c.gz) == slurp(fixture(c.plain)));
}

TEST_CASE("gunzip: the fixtures have the header fields they claim", "[gunzip]") {
  CHECK(slurp(fixture("named.gz"))[3] == '\x08');  // FNAME, "named.txt"
  CHECK(slurp(fixture("named.gz")).substr(10, 10) == std::string("named.txt\0", 10));
  CHECK(slurp(fixture("unnamed.gz"))[3] == '\0');
  CHECK(slurp(fixture("two-members.gz")) == slurp(fixture("tiny.gz")) + slurp(fixture("text-9.gz")));
}

TEST_CASE("gunzip: every combination of header flags and fields", "[gunzip]") {
  const unsigned flags = GENERATE(range(0U, 32U));  // FTEXT 1, FHCRC 2, FEXTRA 4, FNAME 8, FCOMMENT 16
  CAPTURE(flags);
  const std::string file = with_header_fields(slurp(fixture("unnamed.gz")), flags);
  const std::string plain = slurp(fixture("named.txt"));
  CHECK(gunzip(file, "t.gz") == plain);
  const std::size_t header_size = file.size() - (slurp(fixture("unnamed.gz")).size() - 10);
  for (std::size_t n = 2; n <= header_size; ++n) {  // cut inside the header or its fields
    CAPTURE(n);
    CHECK(error_of(file.substr(0, n)) == E + "truncated gzip data");
  }
  if ((flags & 0x02U) != 0) {
    for (std::size_t i = header_size - 2; i < header_size; ++i) {
      std::string bad = file;
      bad[i] = static_cast<char>(bad[i] ^ 0x10);
      CHECK(error_of(bad) == E + "header CRC mismatch");
    }
  }
}

TEST_CASE("gunzip: random stored, fixed and dynamic blocks decode to their reference expansion", "[gunzip]") {
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    CAPTURE(seed);
    const Stream s = random_stream(seed);
    CHECK(gunzip(s.gz, "t.gz") == s.plain);
  }
}

TEST_CASE("gunzip: concatenated members decode one after the other", "[gunzip]") {
  const Stream a = random_stream(101), b = random_stream(102);
  const std::string tiny = slurp(fixture("tiny.gz")), empty = slurp(fixture("empty.gz"));
  CHECK(gunzip(a.gz + b.gz, "t.gz") == a.plain + b.plain);
  CHECK(gunzip(empty + tiny + empty + a.gz, "t.gz") == slurp(fixture("tiny.txt")) + a.plain);
  CHECK(gunzip(empty + empty, "t.gz").empty());
}

TEST_CASE("gunzip: is_gzip looks at the magic only", "[gunzip]") {
  CHECK(chatrl::bench::is_gzip(std::string("\x1f\x8b", 2)));
  CHECK(chatrl::bench::is_gzip(slurp(fixture("tiny.gz"))));
  CHECK_FALSE(chatrl::bench::is_gzip(""));
  CHECK_FALSE(chatrl::bench::is_gzip("\x1f"));
  CHECK_FALSE(chatrl::bench::is_gzip("\x8b\x1f"));
  CHECK_FALSE(chatrl::bench::is_gzip(slurp(fixture("text.txt"))));
}

TEST_CASE("gunzip: every prefix of a file is truncated, never a crash", "[gunzip]") {
  const std::string name = GENERATE(as<std::string>{}, "tiny.gz", "empty.gz", "text-9.gz", "random.gz", "named.gz");
  CAPTURE(name);
  const std::string file = slurp(fixture(name));
  CHECK(error_of(file.substr(0, 0)) == E + "not a gzip file");
  CHECK(error_of(file.substr(0, 1)) == E + "not a gzip file");
  for (std::size_t n = 2; n < file.size(); ++n) {
    CAPTURE(n);
    CHECK(error_of(file.substr(0, n)) == E + "truncated gzip data");
  }
}

TEST_CASE("gunzip: a prefix of two members is truncated unless it ends between them", "[gunzip]") {
  const std::string file = slurp(fixture("two-members.gz"));
  const std::size_t first = slurp(fixture("tiny.gz")).size();
  for (std::size_t n = 2; n < file.size(); ++n) {
    CAPTURE(n);
    if (n == first)
      CHECK(gunzip(file.substr(0, n), "t.gz") == slurp(fixture("tiny.txt")));
    else
      CHECK(error_of(file.substr(0, n)) == E + "truncated gzip data");
  }
}

TEST_CASE("gunzip: a bit flipped anywhere gives the original or a one-line error", "[gunzip]") {
  // Flips in MTIME, XFL, OS, FTEXT or the final byte's unused bits change nothing; elsewhere a check must fail
  // (a different output passing CRC-32 and ISIZE has odds of 2^-32 per case, and these cases are fixed).
  std::vector<std::pair<std::string, std::string>> files = {{slurp(fixture("tiny.gz")), slurp(fixture("tiny.txt"))},
                                                            {slurp(fixture("named.gz")), slurp(fixture("named.txt"))},
                                                            {slurp(fixture("text-9.gz")), slurp(fixture("text.txt"))}};
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Stream s = random_stream(seed);
    files.emplace_back(std::move(s.gz), std::move(s.plain));
  }
  Rng rng{7};
  for (std::size_t f = 0; f < files.size(); ++f) {
    const std::string& file = files[f].first;
    const std::size_t bits = file.size() * 8;
    const std::size_t trials = std::min<std::size_t>(bits, 600);  // small files: every bit
    for (std::size_t t = 0; t < trials; ++t) {
      const std::size_t bit = trials == bits ? t : rng.below(bits);
      CAPTURE(f, bit);
      std::string bad = file;
      bad[bit / 8] = static_cast<char>(bad[bit / 8] ^ (1 << (bit % 8)));
      const std::string what = error_of(bad);
      if (what == "no error") {
        CHECK(gunzip(bad, "t.gz") == files[f].second);
      } else {
        CHECK(what.rfind(E, 0) == 0);
        CHECK(what.find('\n') == std::string::npos);
      }
    }
  }
}

TEST_CASE("gunzip: a wrong CRC-32 or ISIZE is refused", "[gunzip]") {
  const std::string file = slurp(fixture("text-9.gz"));
  for (std::size_t i = 0; i < 8; ++i) {
    CAPTURE(i);
    std::string bad = file;
    bad[file.size() - 8 + i] = static_cast<char>(bad[file.size() - 8 + i] ^ 0x01);
    CHECK(error_of(bad) == E + (i < 4 ? "CRC-32 mismatch" : "length mismatch"));
  }
  std::string first_bad = slurp(fixture("two-members.gz"));  // the first member's CRC, in the middle of the file
  const std::size_t first = slurp(fixture("tiny.gz")).size();
  first_bad[first - 8] = static_cast<char>(first_bad[first - 8] ^ 0x80);
  CHECK(error_of(first_bad) == E + "CRC-32 mismatch");
}

TEST_CASE("gunzip: a bad magic, method, flag or trailing byte is refused", "[gunzip]") {
  const std::string tiny = slurp(fixture("tiny.gz"));
  std::string bad = tiny;
  bad[1] = '\x8c';
  CHECK(error_of(bad) == E + "not a gzip file");
  CHECK(error_of(slurp(fixture("text.txt"))) == E + "not a gzip file");
  CHECK(error_of("") == E + "not a gzip file");
  for (int method : {0, 7, 9, 255}) {
    bad = tiny;
    bad[2] = static_cast<char>(method);
    CHECK(error_of(bad) == E + "unsupported compression method " + std::to_string(method));
  }
  for (unsigned flag : {0x20U, 0x40U, 0x80U}) {
    bad = tiny;
    bad[3] = static_cast<char>(flag);
    CHECK(error_of(bad) == E + "reserved header flags set");
  }
  CHECK(error_of(tiny + "x") == E + "trailing garbage after gzip data");
  CHECK(error_of(tiny + "\x1f\x8c") == E + "trailing garbage after gzip data");
  CHECK(error_of(tiny + std::string(4, '\0')) == E + "trailing garbage after gzip data");
  CHECK(error_of(tiny + "\x1f") == E + "truncated gzip data");
  CHECK(error_of(tiny + "\x1f\x8b\x08") == E + "truncated gzip data");
}

TEST_CASE("gunzip: block type 3 is refused", "[gunzip]") {
  std::string bad = slurp(fixture("tiny.gz"));
  bad[10] = static_cast<char>(bad[10] | 0x06);  // first block's BTYPE bits
  CHECK(error_of(bad) == E + "invalid block type");
  BitWriter w;  // a stored block first, then a non-final block of type 3
  w.put(0, 3);
  w.align();
  w.put(0, 16);
  w.put(0xFFFF, 16);
  w.put(6, 3);
  CHECK(error_of(member(w.bytes + std::string(8, '\0'), "")) == E + "invalid block type");
}

TEST_CASE("gunzip: stored blocks, empty or not, and their length check", "[gunzip]") {
  BitWriter w;
  const std::string parts[3] = {"stored ", "", "blocks"};
  for (int i = 0; i < 3; ++i) {
    w.put(0, 3);  // not final, stored
    w.align();
    w.put(static_cast<std::uint32_t>(parts[i].size()), 16);
    w.put(~static_cast<std::uint32_t>(parts[i].size()) & 0xFFFFU, 16);
    for (char c : parts[i]) w.put(static_cast<unsigned char>(c), 8);
  }
  const Code lit = fixed_litlen();
  w.put(1, 1);  // final, fixed: "!" and a 3-byte match 1 back
  w.put(1, 2);
  lit.put(w, '!');
  put_match(w, lit, fixed_dist(), 3, 1);
  lit.put(w, 256);
  CHECK(gunzip(member(w.bytes, "stored blocks!!!!"), "t.gz") == "stored blocks!!!!");

  BitWriter bad;
  bad.put(1, 3);
  bad.align();
  bad.put(5, 16);
  bad.put(0xFFFF, 16);  // NLEN not the complement of LEN
  CHECK(error_of(member(bad.bytes + "12345", "12345")) == E + "invalid stored block lengths");
  BitWriter cut;
  cut.put(1, 3);
  cut.align();
  cut.put(500, 16);
  cut.put(~500U & 0xFFFFU, 16);
  CHECK(error_of(member(cut.bytes + "12345", "12345")) == E + "truncated gzip data");
}

TEST_CASE("gunzip: over-subscribed and incomplete Huffman codes are refused", "[gunzip]") {
  const std::string TRAILER(8, '\0');  // the error comes before the trailer is read
  {
    BitWriter w;  // code-length code: four symbols (16, 17, 18, 0) of length 1
    w.put(5, 3);
    w.put(0, 5);
    w.put(0, 5);
    w.put(0, 4);
    for (int i = 0; i < 4; ++i) w.put(1, 3);
    CHECK(error_of(member(w.bytes + TRAILER, "")) == E + "invalid Huffman code lengths");
  }
  {
    BitWriter w;  // code-length code: one symbol of length 1, incomplete (zlib refuses it too)
    w.put(5, 3);
    w.put(0, 5);
    w.put(0, 5);
    w.put(0, 4);
    w.put(0, 3);
    w.put(0, 3);
    w.put(0, 3);
    w.put(1, 3);
    CHECK(error_of(member(w.bytes + TRAILER, "")) == E + "invalid Huffman code lengths");
  }
  struct Case {
    std::vector<unsigned> lit, dist;
    const char* what;
  };
  std::vector<unsigned> over(257, 0), incomplete(257, 0), no_end(257, 0), ok(257, 0);
  over[0] = over[1] = over[2] = over[256] = 1;  // four codes of one bit
  incomplete[0] = 1;                            // 1/2 + 1/4 leaves a quarter of the code space
  incomplete[256] = 2;
  no_end[0] = no_end[1] = 1;
  ok[0] = ok[256] = 1;
  const Case cases[] = {
      {over, {1}, "invalid Huffman code lengths"},
      {incomplete, {1}, "invalid Huffman code lengths"},
      {no_end, {1}, "missing end-of-block code"},
      {ok, {1, 1, 1}, "invalid Huffman code lengths"},  // distance code over-subscribed
      {ok, {1, 2}, "invalid Huffman code lengths"},     // distance code incomplete with two codes
  };
  for (const Case& c : cases) {
    CAPTURE(c.what);
    BitWriter w;
    dynamic_header(w, true, c.lit, c.dist);
    CHECK(error_of(member(w.bytes + TRAILER, "")) == E + c.what);
  }
}

TEST_CASE("gunzip: bad code-length repeats and symbol counts are refused", "[gunzip]") {
  const std::string TRAILER(8, '\0');
  const auto header = [](BitWriter& w, unsigned hlit, unsigned hdist) {
    w.put(5, 3);  // final, dynamic
    w.put(hlit, 5);
    w.put(hdist, 5);
    w.put(0, 4);  // four code-length code lengths: 16, 17, 18, 0
    w.put(1, 3);  // 16: code 0
    w.put(0, 3);  // 17: unused
    w.put(1, 3);  // 18: code 1
    w.put(0, 3);  // 0: unused
  };
  BitWriter first;
  header(first, 0, 0);
  first.put_code(0, 1);  // 16 (repeat the previous length) with no previous length
  first.put(0, 2);
  CHECK(error_of(member(first.bytes + TRAILER, "")) == E + "invalid code length repeat");
  BitWriter past;
  header(past, 0, 0);
  for (int i = 0; i < 2; ++i) {  // 2 * 138 zeros, for 257 + 1 lengths
    past.put_code(1, 1);
    past.put(127, 7);
  }
  CHECK(error_of(member(past.bytes + TRAILER, "")) == E + "invalid code length repeat");
  BitWriter lit;
  header(lit, 30, 0);  // 287 literal/length codes
  CHECK(error_of(member(lit.bytes + TRAILER, "")) == E + "too many length or distance symbols");
  BitWriter dist;
  header(dist, 0, 30);  // 31 distance codes
  CHECK(error_of(member(dist.bytes + TRAILER, "")) == E + "too many length or distance symbols");
}

TEST_CASE("gunzip: one distance code of one bit, or none, as RFC 1951 3.2.7 allows", "[gunzip]") {
  std::vector<unsigned> lens(258, 0);
  lens['a'] = 1;
  lens[256] = lens[257] = 2;  // end of block; a match of length 3
  const Code lit(lens);
  {
    BitWriter w;  // "a", then 3 more from 1 back
    dynamic_header(w, true, lens, {1});
    lit.put(w, 'a');
    lit.put(w, 257);
    w.put_code(0, 1);
    lit.put(w, 256);
    CHECK(gunzip(member(w.bytes, "aaaa"), "t.gz") == "aaaa");
  }
  {
    BitWriter w;  // the single code's unused pattern: 1
    dynamic_header(w, true, lens, {1});
    lit.put(w, 'a');
    lit.put(w, 257);
    w.put_code(1, 1);
    lit.put(w, 256);
    CHECK(error_of(member(w.bytes + std::string(8, '\0'), "aaaa")) == E + "invalid Huffman code");
  }
  {
    BitWriter w;  // no distance code: literals only
    dynamic_header(w, true, lens, {0});
    lit.put(w, 'a');
    lit.put(w, 'a');
    lit.put(w, 256);
    CHECK(gunzip(member(w.bytes, "aa"), "t.gz") == "aa");
  }
  {
    BitWriter w;  // no distance code, yet a match
    dynamic_header(w, true, lens, {0});
    lit.put(w, 'a');
    lit.put(w, 257);
    lit.put(w, 256);
    CHECK(error_of(member(w.bytes + std::string(8, '\0'), "aaaa")) == E + "invalid Huffman code");
  }
  {
    std::vector<unsigned> only_end(257, 0);  // a literal/length code of one symbol: end of block
    only_end[256] = 1;
    BitWriter w;
    dynamic_header(w, true, only_end, {0});
    w.put_code(0, 1);
    CHECK(gunzip(member(w.bytes, ""), "t.gz").empty());
  }
}

TEST_CASE("gunzip: reserved symbols and distances before the start are refused", "[gunzip]") {
  const Code lit = fixed_litlen(), dist = fixed_dist();
  const std::string TRAILER(8, '\0');
  const auto fixed = [](BitWriter& w) {
    w.put(1, 1);
    w.put(1, 2);
  };
  for (std::size_t symbol : {286U, 287U}) {
    BitWriter w;
    fixed(w);
    lit.put(w, 'x');
    lit.put(w, symbol);
    CHECK(error_of(member(w.bytes + TRAILER, "")) == E + "invalid literal/length code");
  }
  for (std::size_t symbol : {30U, 31U}) {
    BitWriter w;
    fixed(w);
    lit.put(w, 'x');
    lit.put(w, 257);
    dist.put(w, symbol);
    CHECK(error_of(member(w.bytes + TRAILER, "")) == E + "invalid distance code");
  }
  BitWriter far;  // 2 back after 1 byte
  fixed(far);
  lit.put(far, 'x');
  put_match(far, lit, dist, 3, 2);
  CHECK(error_of(member(far.bytes + TRAILER, "")) == E + "distance too far back");
  BitWriter first;  // a match as the very first symbol
  fixed(first);
  put_match(first, lit, dist, 3, 1);
  CHECK(error_of(member(first.bytes + TRAILER, "")) == E + "distance too far back");
  // A member's matches do not reach into the member before it, as gzip -d decodes them: tiny.txt ends in '\n',
  // so reaching back would give "\n\n\n" and pass the checks.
  BitWriter second;
  fixed(second);
  put_match(second, lit, dist, 3, 1);
  lit.put(second, 256);
  CHECK(error_of(slurp(fixture("tiny.gz")) + member(second.bytes, "\n\n\n")) == E + "distance too far back");
  BitWriter exact;  // 32768 back, the farthest, over a stored block of 32768 bytes
  exact.put(0, 3);
  exact.align();
  exact.put(32768, 16);
  exact.put(~32768U & 0xFFFFU, 16);
  std::string plain;
  for (int i = 0; i < 32768; ++i) plain += static_cast<char>('a' + i % 26);
  exact.bytes += plain;
  fixed(exact);
  put_match(exact, lit, dist, 258, 32768);
  lit.put(exact, 256);
  const std::string expect = plain + plain.substr(0, 258);
  CHECK(gunzip(member(exact.bytes, expect), "t.gz") == expect);
}

TEST_CASE("gunzip: read_file_maybe_gzip decodes gzip files and passes others through", "[gunzip]") {
  CHECK(chatrl::bench::read_file_maybe_gzip(fixture("text-9.gz")) == slurp(fixture("text.txt")));
  CHECK(chatrl::bench::read_file_maybe_gzip(fixture("text.txt")) == slurp(fixture("text.txt")));
  CHECK(chatrl::bench::read_file_maybe_gzip(fixture("random.bin")) == slurp(fixture("random.bin")));
  CHECK(chatrl::bench::read_file_maybe_gzip(fixture("empty.txt")).empty());
  const std::string missing = fixture("no-such-file.gz");
  try {
    chatrl::bench::read_file_maybe_gzip(missing);
    FAIL("no error");
  } catch (const UsageError& e) {
    CHECK(std::string(e.what()) == missing + ": error: cannot open: " + std::strerror(ENOENT));
  }
  const std::string dir = fixture("");
  try {
    chatrl::bench::read_file_maybe_gzip(dir);
    FAIL("no error");
  } catch (const UsageError& e) {
    CHECK(std::string(e.what()) == dir + ": error: is a directory, not a file");
  }
}

TEST_CASE("gunzip: the real server's hold log (shared data)", "[gunzip]") {
  const std::string dir = real_dir();
  if (dir.empty() || !std::filesystem::exists(dir + "/v19-hold-log.rcg.gz")) {
    WARN("shared data folder not found (set CHATRL_KEEPAWAY_REAL): skipped");
    return;
  }
  const std::string text = chatrl::bench::read_file_maybe_gzip(dir + "/v19-hold-log.rcg.gz");
  CHECK(text.rfind("ULG5\n", 0) == 0);
  CHECK(std::count(text.begin(), text.end(), '\n') == 5990);
  CHECK(text.size() == 12332859U);  // gzip -l v19-hold-log.rcg.gz
}
