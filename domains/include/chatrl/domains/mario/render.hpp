// SPDX-License-Identifier: MIT
// render.hpp: an ASCII frame of the camera view (320 x 240 px = 20 x 15 tiles, plus the partly visible
// 21st column) into a caller buffer, for watching episodes and for human play. One character per tile,
// rows separated by '\n', then a status line; NUL-terminated when it fits. Legend: '#' ground/rock/used,
// '=' hill top, '.' hill body, 'B' brick, '?' question or coin brick, 'o' coin, '|' pipe, 'C' cannon,
// 'F' exit, 'M' large Mario, 'm' small Mario, 'g' goomba, 'k' koopa, 'w' winged, 's' spiky, 'p' piranha,
// 'u' shell, 'b' bullet bill, 'h' mushroom, 'f' flower, '*' fireball. No heap; cost: one pass over the view.
#pragma once

#include "chatrl/domains/mario/engine.hpp"
#include "chatrl/domains/mario/level.hpp"
#include "chatrl/domains/mario/spec.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl::domains::mario {

inline constexpr std::int32_t RENDER_COLS = VIEW_W_PX / TILE_PX + 1;  // 21: the view straddles a tile edge
inline constexpr std::int32_t RENDER_ROWS = HEIGHT_TILES;
/// Buffer size that always holds a frame: the grid with newlines plus a status line.
inline constexpr std::size_t RENDER_BUFFER_BYTES = static_cast<std::size_t>((RENDER_COLS + 1) * RENDER_ROWS) + 80;

constexpr char tile_char(std::uint8_t t) noexcept {
  switch (t) {
    case GROUND: case ROCK: case USED: return '#';
    case PLATFORM: return '=';
    case HILL: return '.';
    case BRICK: return 'B';
    case BRICK_COIN: case BRICK_POWER: case Q_COIN: case Q_POWER: case Q_MULTI: return '?';
    case COIN: return 'o';
    case PIPE: return '|';
    case CANNON: case CANNON_BODY: return 'C';
    case EXIT: return 'F';
    default: return ' ';
  }
}

constexpr char kind_char(Kind k) noexcept {
  switch (k) {
    case Kind::goomba: return 'g';
    case Kind::red_koopa: case Kind::green_koopa: return 'k';
    case Kind::goomba_winged: case Kind::red_koopa_winged: case Kind::green_koopa_winged: case Kind::wave_goomba:
    case Kind::spiky_winged:
      return 'w';
    case Kind::spiky: return 's';
    case Kind::piranha: return 'p';
    case Kind::shell: return 'u';
    case Kind::bullet_bill: return 'b';
    case Kind::mushroom: return 'h';
    case Kind::fire_flower: return 'f';
    case Kind::fireball: return '*';
    case Kind::none: return ' ';
  }
  return ' ';
}

namespace detail {
inline std::size_t put_int(char* out, std::size_t cap, std::size_t n, std::int32_t v) noexcept {
  char tmp[12];
  std::size_t k = 0;
  const bool neg = v < 0;
  std::uint32_t u = neg ? 0U - static_cast<std::uint32_t>(v) : static_cast<std::uint32_t>(v);
  do {
    tmp[k++] = static_cast<char>('0' + u % 10U);
    u /= 10U;
  } while (u != 0 && k < sizeof tmp);
  if (neg && n < cap) out[n++] = '-';
  while (k > 0 && n < cap) out[n++] = tmp[--k];
  return n;
}
inline std::size_t put_str(char* out, std::size_t cap, std::size_t n, const char* s) noexcept {
  while (*s != '\0' && n < cap) out[n++] = *s++;
  return n;
}
}  // namespace detail

/// Writes the frame into out[0, cap); returns the characters written (without the NUL, which is added when
/// there is room). A short buffer gets a truncated frame, never an overrun.
template <class S>
std::size_t render(const Engine<S>& e, char* out, std::size_t cap) noexcept {
  if (out == nullptr || cap == 0) return 0;
  std::array<char, static_cast<std::size_t>(RENDER_COLS * RENDER_ROWS)> grid{};
  const std::int32_t cam = trunc_int(e.camera_x());
  const std::int32_t x0 = cam / TILE_PX;
  const Level& lv = e.level();
  for (std::int32_t r = 0; r < RENDER_ROWS; ++r)
    for (std::int32_t c = 0; c < RENDER_COLS; ++c) {
      const std::int32_t x = x0 + c;
      grid[static_cast<std::size_t>(r * RENDER_COLS + c)] = x < lv.length ? tile_char(lv.at(x, r)) : ' ';
    }
  auto plot = [&](std::int32_t px_x, std::int32_t px_y, char ch) {
    const std::int32_t c = px_x / TILE_PX - x0, r = px_y / TILE_PX;
    if (px_x >= 0 && px_y >= 0 && c >= 0 && c < RENDER_COLS && r >= 0 && r < RENDER_ROWS)
      grid[static_cast<std::size_t>(r * RENDER_COLS + c)] = ch;
  };
  for (std::size_t i = 0; i < e.num_sprites(); ++i) {
    const Body<S>& b = e.sprite(i);
    if (b.dead_time == 0) plot(trunc_int(b.x), trunc_int(b.y), kind_char(b.kind));
  }
  const MarioBody<S>& m = e.mario();
  const std::int32_t mx = trunc_int(m.x), my = trunc_int(m.y);
  plot(mx, my, m.large ? 'M' : 'm');
  if (m.large) plot(mx, my - TILE_PX, 'M');
  std::size_t n = 0;
  for (std::int32_t r = 0; r < RENDER_ROWS; ++r) {
    for (std::int32_t c = 0; c < RENDER_COLS && n < cap; ++c) out[n++] = grid[static_cast<std::size_t>(r * RENDER_COLS + c)];
    if (n < cap) out[n++] = '\n';
  }
  n = detail::put_str(out, cap, n, "t=");
  n = detail::put_int(out, cap, n, e.ticks());
  n = detail::put_str(out, cap, n, " x=");
  n = detail::put_int(out, cap, n, mx);
  n = detail::put_str(out, cap, n, " score=");
  n = detail::put_int(out, cap, n, e.counters().bonus + 1);
  n = detail::put_str(out, cap, n, " coins=");
  n = detail::put_int(out, cap, n, e.counters().coins);
  n = detail::put_str(out, cap, n, " mode=");
  n = detail::put_int(out, cap, n, static_cast<std::int32_t>(m.mode()));
  n = detail::put_str(out, cap, n, e.status() == Status::win ? " WIN" : (e.status() == Status::dead ? " DEAD" : ""));
  if (n < cap) out[n++] = '\n';
  if (n < cap) out[n] = '\0';
  return n;
}

}  // namespace chatrl::domains::mario
