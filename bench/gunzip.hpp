// SPDX-License-Identifier: MIT
// gunzip.hpp: a whole-buffer gzip (RFC 1952) and DEFLATE (RFC 1951) decoder, so chat-bench reads the soccer
// server's .rcg.gz logs without zlib (host only). Stored, fixed and dynamic Huffman blocks, every header flag,
// and concatenated members one after another as gzip -d does; each member's CRC-32 and ISIZE are checked.
// Huffman codes decode by table: one lookup in a 10-bit (literal/length) or 8-bit (distance) first level, a second
// for the longer codes. Every malformed input throws UsageError "<name>: error: <what>". Reads never leave the
// input: past its end the bit reader supplies zero bytes and counts them, and a stream that used them is
// "truncated", so each loop ends within 64 bits of the input's end. Cost: the output plus at most 115 KB of
// tables; at -O2 about 1 ns per output byte, plus the page faults of a fresh output (70 MB of .rcg text: 0.2 s).
#pragma once

#include "cli.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace chatrl::bench {

namespace detail {

// ---- CRC-32 (RFC 1952 section 8: the reflected polynomial 0xEDB88320, preset and final complement) ----

/// Slice-by-8 tables: t[k][b] is the CRC register after byte b followed by k zero bytes.
struct Crc32Tables {
  std::uint32_t t[8][256];
};

constexpr Crc32Tables make_crc32_tables() {
  Crc32Tables r{};
  for (std::uint32_t b = 0; b < 256; ++b) {
    std::uint32_t c = b;
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? (c >> 1) ^ 0xEDB88320U : c >> 1;
    r.t[0][b] = c;
  }
  for (std::size_t k = 1; k < 8; ++k)
    for (std::size_t b = 0; b < 256; ++b) r.t[k][b] = (r.t[k - 1][b] >> 8) ^ r.t[0][r.t[k - 1][b] & 0xFFU];
  return r;
}

inline constexpr Crc32Tables CRC32_TABLES = make_crc32_tables();
static_assert(CRC32_TABLES.t[0][1] == 0x77073096U && CRC32_TABLES.t[0][255] == 0x2D02EF8DU,
              "CRC-32 table: entries 1 and 255 of the standard table (RFC 1952 section 8 sample code)");

/// CRC-32 of n bytes, continuing `crc` (0 for a fresh start), as gzip stores it. ~1 cycle per byte.
inline std::uint32_t crc32(std::uint32_t crc, const unsigned char* p, std::size_t n) {
  const auto& t = CRC32_TABLES.t;
  crc = ~crc;
  for (; n >= 8; n -= 8, p += 8) {
    const std::uint32_t lo =
        crc ^ (std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[3]} << 24);
    const std::uint32_t hi =
        std::uint32_t{p[4]} | std::uint32_t{p[5]} << 8 | std::uint32_t{p[6]} << 16 | std::uint32_t{p[7]} << 24;
    crc = t[7][lo & 0xFFU] ^ t[6][(lo >> 8) & 0xFFU] ^ t[5][(lo >> 16) & 0xFFU] ^ t[4][lo >> 24] ^ t[3][hi & 0xFFU] ^
          t[2][(hi >> 8) & 0xFFU] ^ t[1][(hi >> 16) & 0xFFU] ^ t[0][hi >> 24];
  }
  for (; n > 0; --n, ++p) crc = t[0][(crc ^ *p) & 0xFFU] ^ (crc >> 8);
  return ~crc;
}

// ---- Huffman decoding tables ----
// An entry is one uint32: bits 0-7 the code length to consume, 8-11 the extra bits that follow the code (for a
// subtable pointer: the subtable's index bits), 12-15 the kind, 16-31 the value (a literal byte, a length or
// distance base, a subtable's offset in the same array).

inline constexpr std::uint32_t KIND_LITERAL = 0;   // value: a byte (or a code-length symbol 0..18)
inline constexpr std::uint32_t KIND_BASE = 1;      // value: length or distance base, plus `extra` bits
inline constexpr std::uint32_t KIND_END = 2;       // end of block (literal/length symbol 256)
inline constexpr std::uint32_t KIND_SUBTABLE = 3;  // value: offset of the second level, `extra` its index bits
inline constexpr std::uint32_t KIND_UNUSED = 4;    // a bit pattern no code has (incomplete or empty code)
inline constexpr std::uint32_t KIND_RESERVED = 5;  // literal/length 286, 287 or distance 30, 31: never valid

constexpr std::uint32_t huff_entry(std::uint32_t kind, std::uint32_t value, std::uint32_t extra, std::uint32_t len) {
  return value << 16 | kind << 12 | extra << 8 | len;
}
constexpr std::uint32_t entry_len(std::uint32_t e) { return e & 0xFFU; }
constexpr std::uint32_t entry_extra(std::uint32_t e) { return (e >> 8) & 0xFU; }
constexpr std::uint32_t entry_kind(std::uint32_t e) { return (e >> 12) & 0xFU; }
constexpr std::uint32_t entry_value(std::uint32_t e) { return e >> 16; }

inline constexpr unsigned MAX_CODE_BITS = 15;  // RFC 1951 3.2.7: code lengths 0..15
inline constexpr unsigned LITLEN_ROOT_BITS = 10, DIST_ROOT_BITS = 8, CODELEN_BITS = 7;
inline constexpr std::size_t NUM_LITLEN = 288, NUM_DIST = 32, NUM_CODELEN = 19;
// A first level, plus at most one subtable of 2^(15 - root) entries per code longer than the root.
inline constexpr std::size_t LITLEN_TABLE_SIZE =
    (std::size_t{1} << LITLEN_ROOT_BITS) + NUM_LITLEN * (std::size_t{1} << (MAX_CODE_BITS - LITLEN_ROOT_BITS));
inline constexpr std::size_t DIST_TABLE_SIZE =
    (std::size_t{1} << DIST_ROOT_BITS) + NUM_DIST * (std::size_t{1} << (MAX_CODE_BITS - DIST_ROOT_BITS));
inline constexpr std::size_t CODELEN_TABLE_SIZE = std::size_t{1} << CODELEN_BITS;
static_assert(LITLEN_TABLE_SIZE < 65536 && DIST_TABLE_SIZE < 65536, "a subtable offset must fit the 16-bit value");

// RFC 1951 3.2.5: lengths 3..258 (symbols 257..285) and distances 1..32768 (symbols 0..29), base and extra bits.
inline constexpr std::array<std::uint16_t, 29> LENGTH_BASE = {
    3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 15, 17, 19, 23, 27, 31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
inline constexpr std::array<std::uint8_t, 29> LENGTH_EXTRA = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                                              2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
inline constexpr std::array<std::uint16_t, 30> DIST_BASE = {
    1,   2,   3,   4,   5,   7,    9,    13,   17,   25,   33,   49,   65,    97,    129,
    193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
inline constexpr std::array<std::uint8_t, 30> DIST_EXTRA = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                                            6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};

constexpr std::array<std::uint32_t, NUM_LITLEN> make_litlen_symbols() {
  std::array<std::uint32_t, NUM_LITLEN> s{};
  for (std::uint32_t i = 0; i < 256; ++i) s[i] = huff_entry(KIND_LITERAL, i, 0, 0);
  s[256] = huff_entry(KIND_END, 0, 0, 0);
  for (std::size_t i = 0; i < LENGTH_BASE.size(); ++i)
    s[257 + i] = huff_entry(KIND_BASE, LENGTH_BASE[i], LENGTH_EXTRA[i], 0);
  s[286] = s[287] = huff_entry(KIND_RESERVED, 0, 0, 0);
  return s;
}
constexpr std::array<std::uint32_t, NUM_DIST> make_dist_symbols() {
  std::array<std::uint32_t, NUM_DIST> s{};
  for (std::size_t i = 0; i < DIST_BASE.size(); ++i) s[i] = huff_entry(KIND_BASE, DIST_BASE[i], DIST_EXTRA[i], 0);
  s[30] = s[31] = huff_entry(KIND_RESERVED, 0, 0, 0);
  return s;
}
constexpr std::array<std::uint32_t, NUM_CODELEN> make_codelen_symbols() {
  std::array<std::uint32_t, NUM_CODELEN> s{};
  for (std::uint32_t i = 0; i < NUM_CODELEN; ++i) s[i] = huff_entry(KIND_LITERAL, i, 0, 0);
  return s;
}
inline constexpr std::array<std::uint32_t, NUM_LITLEN> LITLEN_SYMBOLS = make_litlen_symbols();
inline constexpr std::array<std::uint32_t, NUM_DIST> DIST_SYMBOLS = make_dist_symbols();
inline constexpr std::array<std::uint32_t, NUM_CODELEN> CODELEN_SYMBOLS = make_codelen_symbols();
static_assert(entry_value(LITLEN_SYMBOLS[285]) == 258 && entry_value(DIST_SYMBOLS[29]) + (1U << 13) - 1 == 32768,
              "RFC 1951 3.2.5: the longest match is 258 bytes, the farthest 32768 bytes back");

/// Which incomplete codes a table accepts (RFC 1951 3.2.7 and zlib's practice): a code of one symbol of length 1
/// (literal/length and distance), and no code at all (distance only: a block of literals).
struct CodeRules {
  bool allow_single = false;
  bool allow_empty = false;
};

/// Fills `table` (first level of 2^root entries, then subtables) with the canonical code of lens[0..num), each
/// used symbol's entry taken from symbols[]. false: the lengths are over-subscribed, or incomplete beyond `rules`.
/// Cost: O(2^root + table entries written). Preconditions: lens[s] <= 15, num <= 288, root <= 10, and `table`
/// holds 2^root + num * 2^(L - root) entries, L the longest length (LITLEN_TABLE_SIZE and DIST_TABLE_SIZE: L = 15).
inline bool build_huffman_table(const std::uint8_t* lens, std::size_t num, const std::uint32_t* symbols, unsigned root,
                                CodeRules rules, std::uint32_t* table) {
  std::array<unsigned, MAX_CODE_BITS + 1> count{};
  for (std::size_t s = 0; s < num; ++s) ++count[lens[s]];
  count[0] = 0;
  int left = 1;  // code space still free, in units of 2^-len
  unsigned max_len = 0, used = 0;
  for (unsigned len = 1; len <= MAX_CODE_BITS; ++len) {
    left = 2 * left - static_cast<int>(count[len]);
    if (left < 0) return false;
    if (count[len] != 0) max_len = len;
    used += count[len];
  }
  const std::size_t root_size = std::size_t{1} << root;
  const std::uint32_t unused = huff_entry(KIND_UNUSED, 0, 0, 0);
  std::fill(table, table + root_size, unused);
  if (max_len == 0) return rules.allow_empty;
  if (left > 0 && !(rules.allow_single && used == 1 && max_len == 1)) return false;

  std::array<unsigned, MAX_CODE_BITS + 1> next{};
  for (unsigned len = 1, code = 0; len <= MAX_CODE_BITS; ++len) {
    code = (code + count[len - 1]) << 1;
    next[len] = code;
  }
  // Codes are sent most significant bit first, the reader takes bits least significant first: index by the
  // reversed code.
  std::array<std::uint16_t, NUM_LITLEN> rev{};
  std::array<std::uint8_t, std::size_t{1} << LITLEN_ROOT_BITS> sub_len{};  // longest code under each root prefix
  for (std::size_t s = 0; s < num; ++s) {
    const unsigned len = lens[s];
    if (len == 0) continue;
    const unsigned code = next[len]++;
    unsigned r = 0;
    for (unsigned i = 0; i < len; ++i) r |= ((code >> i) & 1U) << (len - 1 - i);
    rev[s] = static_cast<std::uint16_t>(r);
    if (len > root) {
      std::uint8_t& m = sub_len[r & (root_size - 1)];
      m = std::max(m, static_cast<std::uint8_t>(len));
    }
  }
  std::size_t offset = root_size;
  for (std::size_t p = 0; p < root_size; ++p) {
    if (sub_len[p] == 0) continue;
    const unsigned bits = sub_len[p] - root;
    table[p] = huff_entry(KIND_SUBTABLE, static_cast<std::uint32_t>(offset), bits, root);
    std::fill(table + offset, table + offset + (std::size_t{1} << bits), unused);
    offset += std::size_t{1} << bits;
  }
  for (std::size_t s = 0; s < num; ++s) {
    const unsigned len = lens[s];
    if (len == 0) continue;
    const std::uint32_t e = symbols[s] | len;
    if (len <= root) {
      for (std::size_t i = rev[s]; i < root_size; i += std::size_t{1} << len) table[i] = e;
    } else {
      const std::uint32_t sub = table[rev[s] & (root_size - 1)];
      std::uint32_t* base = table + entry_value(sub);
      const std::size_t size = std::size_t{1} << entry_extra(sub);
      for (std::size_t i = std::size_t{rev[s]} >> root; i < size; i += std::size_t{1} << (len - root)) base[i] = e;
    }
  }
  return true;
}

// ---- bit reader ----

inline std::uint64_t load_le64(const unsigned char* p) {
  return std::uint64_t{p[0]} | std::uint64_t{p[1]} << 8 | std::uint64_t{p[2]} << 16 | std::uint64_t{p[3]} << 24 |
         std::uint64_t{p[4]} << 32 | std::uint64_t{p[5]} << 40 | std::uint64_t{p[6]} << 48 | std::uint64_t{p[7]} << 56;
}

/// DEFLATE's bit order (least significant bit of each byte first) over a byte buffer. Bits of `buf` above `count`
/// are zero or copies of the bytes at `pos`, so a refill may OR the same byte in twice.
struct GzBitReader {
  const unsigned char* in = nullptr;
  std::size_t size = 0, pos = 0;
  std::uint64_t buf = 0;
  unsigned count = 0;  // valid bits in buf
  unsigned pad = 0;    // zero bytes supplied past the end of the input (all at the top of buf)

  /// Tops buf up to at least 56 bits (a length and distance pair takes at most 48). false: the bits already used
  /// run past the input's end.
  bool refill() {
    if (size - pos >= 8) {  // branch-free: one load, keep whole bytes
      buf |= load_le64(in + pos) << count;
      pos += (63 - count) >> 3;
      count |= 56;
      return true;
    }
    while (count <= 56) {
      if (pos < size) {
        buf |= std::uint64_t{in[pos++]} << count;
      } else {
        if (overran()) return false;
        ++pad;
      }
      count += 8;
    }
    return true;
  }
  bool overran() const { return count < 8 * pad; }
  void drop(unsigned n) {
    buf >>= n;
    count -= n;
  }
  /// The next n bits (n <= 16, after a refill), as a number sent least significant bit first.
  std::uint32_t take(unsigned n) {
    const auto v = static_cast<std::uint32_t>(buf & ((std::uint64_t{1} << n) - 1));
    drop(n);
    return v;
  }
  /// Skips to a byte boundary and hands the buffered whole bytes back to `pos`. false: truncated.
  bool to_bytes() {
    drop(count & 7U);
    if (overran()) return false;
    pos -= count / 8 - pad;
    buf = 0;
    count = 0;
    pad = 0;
    return true;
  }
};

// ---- the decoder ----

class Inflater {
 public:
  Inflater(std::string_view in, const std::string& name) : name_(name) {
    br_.in = reinterpret_cast<const unsigned char*>(in.data());
    br_.size = in.size();
  }

  std::string run() {
    if (br_.size < 2 || br_.in[0] != 0x1F || br_.in[1] != 0x8B) fail("not a gzip file");
    // The last member's ISIZE sizes the output for the common one-member file; DEFLATE expands at most 1032:1,
    // and a forged ISIZE costs at most 1 GiB of reserve.
    std::size_t hint = 0;
    if (br_.size >= 4) {
      const unsigned char* t = br_.in + br_.size - 4;
      hint = std::size_t{t[0]} | std::size_t{t[1]} << 8 | std::size_t{t[2]} << 16 | std::size_t{t[3]} << 24;
    }
    hint = std::min({hint, br_.size * 1032, std::size_t{1} << 30});
    out_.reserve(hint + OUT_SLACK);
    while (br_.pos < br_.size) member();
    out_.resize(n_);
    return std::move(out_);
  }

 private:
  // Free space kept ahead of every symbol: at least the longest match (258) plus the 8-byte copy's overshoot (7).
  static constexpr std::size_t OUT_SLACK = 320;
  static constexpr std::size_t OUT_STEP = std::size_t{1} << 17;

  [[noreturn]] void fail(const std::string& what) const { throw UsageError(name_ + ": error: " + what); }
  [[noreturn]] void truncated() const { fail("truncated gzip data"); }
  /// A data error, unless the bits that showed it were the zero bytes past the end: then the input is cut short.
  [[noreturn]] void fail_data(const char* what) const {
    if (br_.overran()) truncated();
    fail(what);
  }

  /// Grows out_ (zero-filled by resize) a step at a time into the reserve, so the fill and the decoder's writes
  /// meet in cache; past the reserve std::string's own doubling takes over.
  void ensure_space(std::size_t need) {
    if (out_.size() - n_ >= need) return;
    const std::size_t step = std::min(out_.size() + OUT_STEP, out_.capacity());
    out_.resize(std::max(step, n_ + need));
  }

  std::uint32_t byte() {
    if (br_.pos >= br_.size) truncated();
    return br_.in[br_.pos++];
  }

  /// RFC 1952 2.3: ID1 ID2 CM FLG MTIME(4) XFL OS, then the optional fields FLG names.
  void header() {
    const std::size_t start = br_.pos;
    const bool magic = br_.in[start] == 0x1F && (br_.size - start < 2 || br_.in[start + 1] == 0x8B);
    if (!magic) fail(start == 0 ? "not a gzip file" : "trailing garbage after gzip data");
    byte();
    byte();
    const std::uint32_t method = byte();
    if (method != 8) fail("unsupported compression method " + std::to_string(method));
    const std::uint32_t flags = byte();
    constexpr std::uint32_t FHCRC = 0x02, FEXTRA = 0x04, FNAME = 0x08, FCOMMENT = 0x10, RESERVED = 0xE0;
    if ((flags & RESERVED) != 0) fail("reserved header flags set");
    for (int i = 0; i < 6; ++i) byte();  // MTIME, XFL, OS; FTEXT (0x01) is only a hint
    if ((flags & FEXTRA) != 0) {
      std::uint32_t xlen = byte();
      xlen |= byte() << 8;
      if (br_.size - br_.pos < xlen) truncated();
      br_.pos += xlen;
    }
    if ((flags & FNAME) != 0)
      while (byte() != 0) {
      }
    if ((flags & FCOMMENT) != 0)
      while (byte() != 0) {
      }
    if ((flags & FHCRC) != 0) {
      const std::uint32_t crc = crc32(0, br_.in + start, br_.pos - start) & 0xFFFFU;
      std::uint32_t stored = byte();
      stored |= byte() << 8;
      if (stored != crc) fail("header CRC mismatch");
    }
  }

  void member() {
    member_start_ = n_;
    header();
    bool final_block = false;
    std::uint32_t crc = 0;
    while (!final_block) {
      const std::size_t block_start = n_;
      if (!br_.refill()) truncated();
      final_block = br_.take(1) != 0;
      switch (br_.take(2)) {
        case 0:
          stored_block();
          break;
        case 1:
          if (!fixed_built_) build_fixed();
          inflate_block(fixed_lit_.data(), fixed_dist_.data());
          break;
        case 2:
          read_dynamic_tables();
          inflate_block(lit_.data(), dist_.data());
          break;
        default:
          fail_data("invalid block type");
      }
      // Each block's CRC while its output is still in cache.
      crc = crc32(crc, reinterpret_cast<const unsigned char*>(out_.data()) + block_start, n_ - block_start);
    }
    if (!br_.to_bytes() || br_.size - br_.pos < 8) truncated();
    const unsigned char* t = br_.in + br_.pos;
    const std::uint32_t stored_crc =
        std::uint32_t{t[0]} | std::uint32_t{t[1]} << 8 | std::uint32_t{t[2]} << 16 | std::uint32_t{t[3]} << 24;
    const std::uint32_t isize =
        std::uint32_t{t[4]} | std::uint32_t{t[5]} << 8 | std::uint32_t{t[6]} << 16 | std::uint32_t{t[7]} << 24;
    br_.pos += 8;
    const std::size_t len = n_ - member_start_;
    if (crc != stored_crc) fail("CRC-32 mismatch");
    if (static_cast<std::uint32_t>(len & 0xFFFFFFFFU) != isize) fail("length mismatch");  // ISIZE is mod 2^32
  }

  /// RFC 1951 3.2.4: byte-aligned LEN, NLEN (its complement), then LEN bytes as they are.
  void stored_block() {
    if (!br_.to_bytes() || br_.size - br_.pos < 4) truncated();
    const unsigned char* t = br_.in + br_.pos;
    const std::size_t len = std::size_t{t[0]} | std::size_t{t[1]} << 8;
    const std::size_t nlen = std::size_t{t[2]} | std::size_t{t[3]} << 8;
    if (len != (~nlen & 0xFFFFU)) fail("invalid stored block lengths");
    br_.pos += 4;
    if (br_.size - br_.pos < len) truncated();
    ensure_space(len + OUT_SLACK);
    std::memcpy(out_.data() + n_, br_.in + br_.pos, len);
    n_ += len;
    br_.pos += len;
  }

  /// RFC 1951 3.2.6: literal/length 0..143 8 bits, 144..255 9, 256..279 7, 280..287 8; 32 distances of 5 bits.
  void build_fixed() {
    std::array<std::uint8_t, NUM_LITLEN> lens{};
    std::fill(lens.begin(), lens.begin() + 144, std::uint8_t{8});
    std::fill(lens.begin() + 144, lens.begin() + 256, std::uint8_t{9});
    std::fill(lens.begin() + 256, lens.begin() + 280, std::uint8_t{7});
    std::fill(lens.begin() + 280, lens.end(), std::uint8_t{8});
    std::array<std::uint8_t, NUM_DIST> dist_lens{};
    dist_lens.fill(5);
    fixed_lit_.resize(LITLEN_TABLE_SIZE);
    fixed_dist_.resize(DIST_TABLE_SIZE);
    build_huffman_table(lens.data(), NUM_LITLEN, LITLEN_SYMBOLS.data(), LITLEN_ROOT_BITS, {}, fixed_lit_.data());
    build_huffman_table(dist_lens.data(), NUM_DIST, DIST_SYMBOLS.data(), DIST_ROOT_BITS, {}, fixed_dist_.data());
    fixed_built_ = true;
  }

  /// RFC 1951 3.2.7: HLIT, HDIST, HCLEN, the code-length code, then both codes' lengths run-length coded.
  void read_dynamic_tables() {
    if (!br_.refill()) truncated();
    const unsigned num_lit = br_.take(5) + 257, num_dist = br_.take(5) + 1, num_codelen = br_.take(4) + 4;
    if (num_lit > 286 || num_dist > 30) fail_data("too many length or distance symbols");
    static constexpr std::array<std::uint8_t, NUM_CODELEN> ORDER = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                                                    11, 4,  12, 3, 13, 2, 14, 1, 15};
    std::array<std::uint8_t, NUM_CODELEN> codelen_lens{};
    if (!br_.refill()) truncated();  // 19 * 3 = 57 bits: two refills
    for (unsigned i = 0; i < num_codelen; ++i) {
      if (i == 18 && !br_.refill()) truncated();
      codelen_lens[ORDER[i]] = static_cast<std::uint8_t>(br_.take(3));
    }
    std::array<std::uint32_t, CODELEN_TABLE_SIZE> codelen{};
    if (!build_huffman_table(codelen_lens.data(), NUM_CODELEN, CODELEN_SYMBOLS.data(), CODELEN_BITS, {},
                             codelen.data()))
      fail_data("invalid Huffman code lengths");

    std::array<std::uint8_t, 286 + 30> lens{};
    const unsigned total = num_lit + num_dist;
    for (unsigned i = 0; i < total;) {
      if (!br_.refill()) truncated();
      const std::uint32_t e = codelen[br_.buf & (CODELEN_TABLE_SIZE - 1)];
      br_.drop(entry_len(e));
      const std::uint32_t sym = entry_value(e);
      if (sym < 16) {
        lens[i++] = static_cast<std::uint8_t>(sym);
        continue;
      }
      if (sym == 16 && i == 0) fail_data("invalid code length repeat");
      const std::uint8_t value = sym == 16 ? lens[i - 1] : 0;
      const unsigned repeat = sym == 16 ? 3 + br_.take(2) : sym == 17 ? 3 + br_.take(3) : 11 + br_.take(7);
      if (repeat > total - i) fail_data("invalid code length repeat");
      for (unsigned k = 0; k < repeat; ++k) lens[i++] = value;
    }
    if (lens[256] == 0) fail_data("missing end-of-block code");
    lit_.resize(LITLEN_TABLE_SIZE);
    dist_.resize(DIST_TABLE_SIZE);
    if (!build_huffman_table(lens.data(), num_lit, LITLEN_SYMBOLS.data(), LITLEN_ROOT_BITS, {true, false},
                             lit_.data()) ||
        !build_huffman_table(lens.data() + num_lit, num_dist, DIST_SYMBOLS.data(), DIST_ROOT_BITS, {true, true},
                             dist_.data()))
      fail_data("invalid Huffman code lengths");
  }

  /// Decodes one Huffman block. The hot loop keeps the reader and output cursor in locals: every char store
  /// could alias a member, which would force them through memory.
  void inflate_block(const std::uint32_t* lit, const std::uint32_t* dist) {
    constexpr std::uint64_t LIT_MASK = (std::uint64_t{1} << LITLEN_ROOT_BITS) - 1;
    constexpr std::uint64_t DIST_MASK = (std::uint64_t{1} << DIST_ROOT_BITS) - 1;
    GzBitReader br = br_;
    std::size_t n = n_;
    char* out = out_.data();
    std::size_t cap = out_.size();
    const std::size_t start = member_start_;
    const auto sync = [&] {
      br_ = br;
      n_ = n;
    };
    for (;;) {
      if (cap - n < OUT_SLACK) {
        sync();
        ensure_space(OUT_SLACK);
        out = out_.data();
        cap = out_.size();
      }
      if (!br.refill()) {
        sync();
        truncated();
      }
      std::uint32_t e = lit[br.buf & LIT_MASK];
      if (entry_kind(e) == KIND_SUBTABLE)
        e = lit[entry_value(e) + ((br.buf >> LITLEN_ROOT_BITS) & ((std::uint64_t{1} << entry_extra(e)) - 1))];
      br.drop(entry_len(e));
      if (entry_kind(e) == KIND_LITERAL) {
        out[n++] = static_cast<char>(entry_value(e));
        continue;
      }
      if (entry_kind(e) != KIND_BASE) {
        sync();
        if (entry_kind(e) == KIND_END) {
          if (br_.overran()) truncated();
          return;
        }
        fail_data(entry_kind(e) == KIND_RESERVED ? "invalid literal/length code" : "invalid Huffman code");
      }
      const std::size_t length = entry_value(e) + br.take(entry_extra(e));
      e = dist[br.buf & DIST_MASK];
      if (entry_kind(e) == KIND_SUBTABLE)
        e = dist[entry_value(e) + ((br.buf >> DIST_ROOT_BITS) & ((std::uint64_t{1} << entry_extra(e)) - 1))];
      br.drop(entry_len(e));
      if (entry_kind(e) != KIND_BASE) {
        sync();
        fail_data(entry_kind(e) == KIND_RESERVED ? "invalid distance code" : "invalid Huffman code");
      }
      const std::size_t distance = entry_value(e) + br.take(entry_extra(e));
      if (distance > n - start) {  // a member's matches reach back only into its own output
        sync();
        fail_data("distance too far back");
      }
      char* dst = out + n;
      const char* src = dst - distance;
      if (distance >= 8) {
        // Whole 8-byte chunks: a chunk's source ends before its destination begins, and its bytes past the match
        // land in the slack, to be overwritten.
        for (std::size_t i = 0; i < length; i += 8) std::memcpy(dst + i, src + i, 8);
      } else if (distance == 1) {
        std::memset(dst, *src, length);
      } else {
        for (std::size_t i = 0; i < length; ++i) dst[i] = src[i];
      }
      n += length;
    }
  }

  const std::string& name_;
  GzBitReader br_;
  std::string out_;
  std::size_t n_ = 0;             // bytes of out_ decoded
  std::size_t member_start_ = 0;  // where the current member's output begins
  std::vector<std::uint32_t> lit_, dist_, fixed_lit_, fixed_dist_;
  bool fixed_built_ = false;
};

}  // namespace detail

/// True if `bytes` starts with the gzip magic 1f 8b.
inline bool is_gzip(std::string_view bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1F &&
         static_cast<unsigned char>(bytes[1]) == 0x8B;
}

/// Decodes a whole gzip file (every member, concatenated); `name` prefixes the error messages.
inline std::string gunzip(std::string_view bytes, const std::string& name) {
  return detail::Inflater(bytes, name).run();
}

/// The file's bytes, decoded first if they are gzip.
inline std::string read_file_maybe_gzip(const std::string& path) {
  refuse_directory(path);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw UsageError(path + ": error: cannot open: " + std::strerror(errno));
  std::string bytes;
  std::array<char, 1 << 16> chunk{};
  std::size_t got = 0;
  do {
    got = std::fread(chunk.data(), 1, chunk.size(), f);
    bytes.append(chunk.data(), got);
  } while (got == chunk.size());
  const int err = std::ferror(f) != 0 ? errno : 0;
  std::fclose(f);
  if (err != 0) throw UsageError(path + ": error: cannot read: " + std::strerror(err));
  return is_gzip(bytes) ? gunzip(bytes, path) : bytes;
}

}  // namespace chatrl::bench
