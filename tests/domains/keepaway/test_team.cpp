// SPDX-License-Identifier: MIT
// test_team.cpp: keepaway/spec.hpp's Team for 4v3 and 5v4 (and a 30 m region): the state's size and block order
// (KA WorldModel::keeperStateVars), the framework's tile widths (keeperStateRangesAndResolutions with its
// integer division), the hand-coded rule over N - 1 passes, KeepawayRef::resetField for a fourth and fifth keeper,
// the .kwy header, the third and fourth takers' markMostOpenOpponent, whole games and learning keepers, and fixed
// point against the double reference.
#include "chatrl/domains/keepaway/agent.hpp"
#include "chatrl/domains/keepaway/demonstrators.hpp"
#include "chatrl/domains/keepaway/features.hpp"
#include "chatrl/domains/keepaway/kwy.hpp"
#include "chatrl/domains/keepaway/players.hpp"
#include "chatrl/domains/keepaway/policies.hpp"
#include "chatrl/domains/keepaway/sim.hpp"
#include "chatrl/host/real.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>

using namespace chatrl;
using namespace chatrl::domains::keepaway;

namespace {
using Team4v3 = Team<4, 3>;
using Team5v4 = Team<5, 4>;
using Team3v2Wide = Team<3, 2, 30>;

template <class S>
double d(S v) {
  return v.to_double();
}
template <class S>
Vec2<S> v2(double x, double y) {
  return {S::from_double(x), S::from_double(y)};
}
}  // namespace

TEST_CASE("team: counts, actions and state size 4N + 2M - 3", "[keepaway][team]") {
  static_assert(Team3v2::NUM_STATE_VARS == 13 && Team3v2::NUM_ACTIONS == 3 && Team3v2::NUM_PLAYERS == 5, "3v2");
  static_assert(Team4v3::NUM_STATE_VARS == 19 && Team4v3::NUM_ACTIONS == 4 && Team4v3::NUM_PLAYERS == 7, "4v3");
  static_assert(Team5v4::NUM_STATE_VARS == 25 && Team5v4::NUM_ACTIONS == 5 && Team5v4::NUM_PLAYERS == 9, "5v4");
  // 4v3 blocks: K1_C | K1_K2..K4 | K1_T1..T3 | K2..K4_C | T1..T3_C | K2..K4_Tmin | K2..K4_ang
  static_assert(Team4v3::K1_K_AT == 1 && Team4v3::K1_T_AT == 4 && Team4v3::K_C_AT == 7 && Team4v3::T_C_AT == 10 &&
                    Team4v3::K_T_MIN_AT == 13 && Team4v3::K_ANG_MIN_AT == 16,
                "4v3 block starts");
  static_assert(TileCoder<KeepawayCmac<1024, Team5v4>>::NUM_ACTIVE == 800, "5v4: 25 variables x 32 tilings");
  static_assert(TileCoder<KeepawayCmac<1024, Team5v4>>::NUM_ACTIVE <= TRACE_CAPACITY, "traces hold 5v4's tiles");
  CHECK(Team<3, 2, 30>::half_region_m<Q16_16>() == Q16_16::from_int(15));
  CHECK(Team3v2::getopen_grid_m<Q16_16>() == Q16_16::from_ratio(7, 2));
}

TEST_CASE("team: the framework's tile widths for 4v3 and 5v4", "[keepaway][team][tile_coding]") {
  // keeperStateRangesAndResolutions: 2 + (i - 1) / (N - 2) for the keepers, 3 + (j - 1) / (M - 1) from j = 0
  const std::array<std::int32_t, 19> w43 = {2, 2, 2, 3, 3, 3, 3, 2, 2, 3, 3, 3, 3, 4, 4, 4, 10, 10, 10};
  const std::array<std::int32_t, 25> w54 = {2, 2, 2, 2, 3, 3, 3, 3, 3, 2, 2, 2, 3,
                                            3, 3, 3, 3, 4, 4, 4, 4, 10, 10, 10, 10};
  CHECK(chatrl::domains::keepaway::detail::tile_widths<Team4v3>() == w43);
  CHECK(chatrl::domains::keepaway::detail::tile_widths<Team5v4>() == w54);
  for (std::size_t i = 0; i < w43.size(); ++i) CHECK(KeepawayCmac<1024, Team4v3>::WIDTHS[i] == Q16_16::from_int(w43[i]));
}

TEMPLATE_TEST_CASE("team: 4v3 features in keeperStateVars order", "[keepaway][team][features]", Q16_16, RealD) {
  using S = TestType;
  World<S, Team4v3> w{};
  w.ball.pos = v2<S>(3.5, 0);
  w.players[0].pos = v2<S>(-6, -6);  // K4: farthest from K1
  w.players[1].pos = v2<S>(3, 0);    // K1
  w.players[2].pos = v2<S>(3, 4);    // K2 (4 m)
  w.players[3].pos = v2<S>(3, -5);   // K3 (5 m)
  w.players[4].pos = v2<S>(0, 0);    // T2 (3 m)
  w.players[5].pos = v2<S>(5, 0);    // T1 (2 m)
  w.players[6].pos = v2<S>(-3, 8);   // T3 (10 m)
  const Roles<Team4v3> r = roles_of(w);
  CHECK(r.k == std::array<int, 4>{1, 2, 3, 0});
  CHECK(r.t == std::array<int, 3>{5, 4, 6});
  const Features<S, Team4v3> f = features_of(w);
  auto h = [](double x, double y) { return std::hypot(x, y); };
  auto ang = [&](double kx, double ky, double tx, double ty) {  // angle at K1 (3, 0), degrees
    const double ux = kx - 3, uy = ky, vx = tx - 3, vy = ty;
    return std::acos((ux * vx + uy * vy) / (h(ux, uy) * h(vx, vy))) * 180 / 3.141592653589793;
  };
  const double k[4][2] = {{3, 0}, {3, 4}, {3, -5}, {-6, -6}}, t[3][2] = {{5, 0}, {0, 0}, {-3, 8}};
  std::array<double, 19> expect{};
  expect[0] = 3;
  for (int i = 1; i < 4; ++i) expect[static_cast<std::size_t>(i)] = h(k[i][0] - 3, k[i][1]);
  for (int j = 0; j < 3; ++j) expect[static_cast<std::size_t>(4 + j)] = h(t[j][0] - 3, t[j][1]);
  for (int i = 1; i < 4; ++i) expect[static_cast<std::size_t>(6 + i)] = h(k[i][0], k[i][1]);
  for (int j = 0; j < 3; ++j) expect[static_cast<std::size_t>(10 + j)] = h(t[j][0], t[j][1]);
  for (int i = 1; i < 4; ++i) {
    double dmin = 1e9, amin = 1e9;
    for (const auto& tj : t) {
      dmin = std::min(dmin, h(k[i][0] - tj[0], k[i][1] - tj[1]));
      amin = std::min(amin, ang(k[i][0], k[i][1], tj[0], tj[1]));
    }
    expect[static_cast<std::size_t>(12 + i)] = dmin;
    expect[static_cast<std::size_t>(15 + i)] = amin;
  }
  for (std::size_t i = 0; i < 19; ++i) {
    CAPTURE(i);
    CHECK(d(f[i]) == Approx(expect[i]).margin(2e-3));  // as test_features: rounded norms, CORDIC atan2
  }
}

TEST_CASE("team: the hand-coded rule over N - 1 passes", "[keepaway][team][policies]") {
  using S = RealD;
  Features<S, Team5v4> f{};
  f[Team5v4::K1_T_AT] = S::from_double(5.5);
  CHECK(hand_action<Team5v4>(f) == 0);  // nearest taker over 5 m: hold
  f[Team5v4::K1_T_AT] = S::from_int(3);
  for (std::size_t k = 0; k < 4; ++k) {
    f[Team5v4::K_T_MIN_AT + k] = S::from_int(10);
    f[Team5v4::K_ANG_MIN_AT + k] = S::from_int(40);  // 80 < 90 each
  }
  CHECK(hand_action<Team5v4>(f) == 0);
  f[Team5v4::K_ANG_MIN_AT + 3] = S::from_int(55);  // Pass4: 95
  CHECK(hand_action<Team5v4>(f) == 4);
  f[Team5v4::K_ANG_MIN_AT + 2] = S::from_int(55);  // Pass3: 95, a tie goes to the lower action
  CHECK(hand_action<Team5v4>(f) == 3);
  Demonstrator<S, Team5v4> simple(DemonstratorKind::simple_response, 1);
  CHECK(simple.act(f) == 3);
}

TEMPLATE_TEST_CASE("team: reset puts keepers 4 and 5 at the centre, every taker in the fourth corner",
                   "[keepaway][team][reset]", Q16_16, RealD) {
  using S = TestType;
  Sim<S, Team5v4> sim(Era::v19, 11);
  std::array<int, 5> first_position_use{};
  for (int r = 0; r < 500; ++r) {
    sim.reset_field();
    const auto& w = sim.world();
    CHECK(d(w.ball.pos.x) == -6.0);
    CHECK(d(w.ball.pos.y) == -6.0);
    std::array<int, 4> used{};  // corners 0-2, centre
    int first = -1;
    for (std::size_t i = 0; i < 5; ++i) {
      const double x = d(w.players[i].pos.x), y = d(w.players[i].pos.y);
      int pos = -1;
      if (x >= -10 && x <= -7 && y >= -10 && y <= -7) pos = 0;
      if (x >= 7 && x <= 10 && y >= -10 && y <= -7) pos = 1;
      if (x >= 7 && x <= 10 && y >= 7 && y <= 10) pos = 2;
      if (x >= -1 && x <= 1 && y >= -1 && y <= 1) pos = 3;
      CAPTURE(r, i, x, y);
      REQUIRE(pos >= 0);
      ++used[static_cast<std::size_t>(pos)];
      if (i == 0) first = pos;
    }
    CHECK(used == std::array<int, 4>{1, 1, 1, 2});
    // keeper i takes position (k0 + i) mod 5: keeper 0 is at the centre when k0 is 3 or 4
    ++first_position_use[static_cast<std::size_t>(first == 3 ? 3 : first)];
    for (std::size_t i = 5; i < 9; ++i) {
      const double x = d(w.players[i].pos.x), y = d(w.players[i].pos.y);
      CAPTURE(r, i, x, y);
      CHECK((x >= -10 && x <= -7 && y >= 7 && y <= 10));
    }
  }
  // k0 uniform over 5: keeper 0 in a corner 100 of 500 times each (sd 8.9), at the centre 200 (sd 11)
  for (std::size_t c = 0; c < 3; ++c) CHECK(std::abs(first_position_use[c] - 100) < 45);
  CHECK(std::abs(first_position_use[3] - 200) < 55);
}

TEST_CASE("team: a 30 m region resets and ends at its own edges", "[keepaway][team][referee]") {
  using S = Q16_16;
  Sim<S, Team3v2Wide> sim(Era::v19, 3);
  const auto& w = sim.world();
  CHECK(d(w.ball.pos.x) == -11.0);  // -L/2 + 4
  for (std::size_t i = 3; i < 5; ++i) CHECK((d(w.players[i].pos.x) <= -12 && d(w.players[i].pos.y) >= 12));
  Commands<S, Team3v2Wide> none{};
  sim.world_mut().ball.pos = v2<S>(14.9, 0);
  CHECK(sim.step(none) == EndCause::none);  // out of 20 m's region, inside 30 m's
  sim.world_mut().ball.pos = v2<S>(15, 0);
  CHECK(sim.step(none) == EndCause::out);
}

TEST_CASE("team: the .kwy header names the sizes", "[keepaway][team][kwy]") {
  const std::string h43 = kwy_header<Team4v3>(), h30 = kwy_header<Team3v2Wide>();
  CHECK(h43.rfind("# Keepers: 4\n# Takers:  3\n# Region:  20 x 20\n#\n# Description of Fields:\n", 0) == 0);
  CHECK(h30.rfind("# Keepers: 3\n# Takers:  2\n# Region:  30 x 30\n", 0) == 0);
  CHECK(std::string(KWY_HEADER) == kwy_header<Team3v2>());
  const std::string tail = "# 5) (o)ut of bounds / (t)aken away\n#\n";
  CHECK(h43.substr(h43.size() - tail.size()) == tail);
}

TEMPLATE_TEST_CASE("team: the third taker marks the most open keeper", "[keepaway][team][players]", Q16_16, RealD) {
  using S = TestType;
  using Pl = Players<S, Team4v3>;
  World<S, Team4v3> w{};
  w.ball.pos = v2<S>(-6, -5.5);
  w.players[0].pos = v2<S>(6, -6);   // a taker (T2) in its cone from the ball
  w.players[1].pos = v2<S>(6, 6);    // open: the one to mark (keeper 2 is open too, but later in index order)
  w.players[2].pos = v2<S>(-6, 6);
  w.players[3].pos = v2<S>(-6, -6);  // K1, with the ball (its own cone, of length 0, holds nobody)
  w.players[4].pos = v2<S>(-5, -4);  // T1: nearest the ball
  w.players[5].pos = v2<S>(2, -6);   // T2: in the cone to keeper 0
  w.players[6].pos = v2<S>(9, 9);    // T3: the farthest, marks
  for (auto& p : w.players) p.angle = S{};
  const auto ci = Pl::cycle_info(w);
  CHECK(ci.fastest_keeper == 3);
  const Vec2<S> from = w.players[3].pos, v = w.players[0].pos - from;
  CHECK(Pl::in_cone(v, norm2(v), w.players[5].pos - from));
  CHECK_FALSE(Pl::in_cone(v, norm2(v), w.players[4].pos - from));
  CHECK_FALSE(Pl::in_cone(Vec2<S>{}, S{}, w.players[5].pos - from));  // a cone of length 0
  // marking point: keeper 1 moved 1 m to +x, then 4 m toward the ball
  const Vec2<S> shifted = v2<S>(7, 6), to_ball = w.ball.pos - shifted;
  const Vec2<S> point = shifted + to_ball * (S::from_int(4) / norm(to_ball));
  const Command<S> c = Pl::taker(w, w, 6, ci, Rules<S>::make(Era::v19));
  const Command<S> expect = Pl::move_to(w.players[6], point, Skill<S>::MARK_WHEN_TO_TURN_RAD, Skill<S>::MARK_DIST_BACK_M);
  CHECK(c.type == expect.type);
  CHECK(d(c.power) == Approx(d(expect.power)).margin(1e-3));
  // within 2 m of its point the marker turns to 80 deg off keeper 2's direction, toward the ball's side
  w.players[6].pos = point + v2<S>(0.5, 0.5);
  const Command<S> turn = Pl::mark(w, w, 6, 1);
  REQUIRE(turn.type == CommandType::turn);
  const Vec2<S> to_opp = w.players[1].pos - w.players[6].pos;
  const double face = d(heading(to_opp)) + (d(cross(to_opp, w.ball.pos - w.players[6].pos)) < 0 ? -1 : 1) * 80 * 3.141592653589793 / 180;
  CHECK(d(turn.power) == Approx(std::remainder(face, 2 * 3.141592653589793)).margin(2e-3));  // at rest: moment = bearing
}

TEMPLATE_TEST_CASE("team: 4v3 and 5v4 games run the benchmark policies", "[keepaway][team][game]", Q16_16, RealD) {
  using S = TestType;
  auto run = [](auto team, PolicyKind kind) {
    using T = decltype(team);
    Game<S, T> game(Era::v19, 7);
    BenchmarkPolicy<S, T> brain(kind, 7);
    std::int64_t cycles = 0;
    int taken = 0;
    for (int e = 0; e < 20; ++e) {
      const EpisodeRecord r = game.episode(brain);
      REQUIRE(r.cause != EndCause::none);
      CHECK(r.episode == e + 1);
      cycles += r.duration();
      taken += r.cause == EndCause::taken;
    }
    return std::pair<std::int64_t, int>{cycles, taken};
  };
  for (PolicyKind kind : {PolicyKind::hand, PolicyKind::random, PolicyKind::hold}) {
    CAPTURE(to_string(kind));
    const auto a = run(Team4v3{}, kind), b = run(Team5v4{}, kind);
    CHECK(a.first > 20 * 10);  // every episode longer than 1 s
    CHECK(b.first > 20 * 10);
    CHECK(run(Team4v3{}, kind) == a);  // same seed, same run
  }
}

TEST_CASE("team: 5v4 learning keepers (800 active tiles) learn and stay deterministic", "[keepaway][team][agent]") {
  using S = Q16_16;
  using Keepers = LearningKeepers<S, std::size_t{1} << 10, KeeperTables::per_keeper, Team5v4>;
  auto run = [] {
    Game<S, Team5v4> game(Era::v19, 5);
    auto keepers = std::make_unique<Keepers>(Keepers::params_of(ParamSet::framework), 5);
    std::int64_t cycles = 0;
    for (int e = 0; e < 30; ++e) cycles += game.episode(*keepers).duration();
    return std::pair<std::int64_t, std::uint64_t>{cycles, keepers->decisions()};
  };
  const auto a = run();
  CHECK(a.second > 30);
  CHECK(run() == a);
}

TEST_CASE("team: fixed point and the double reference play 4v3 and 5v4 alike", "[keepaway][team][differential]") {
  // Different rounding sends the runs apart within an episode, so compare the mean duration of the hand-coded
  // keepers over 400 episodes: the difference within 4 standard errors of a difference of two independent means.
  auto mean_se = [](auto team, auto scalar) {
    using T = decltype(team);
    using S = decltype(scalar);
    Game<S, T> game(Era::v19, 1);
    BenchmarkPolicy<S, T> brain(PolicyKind::hand, 1);
    double sum = 0, sum2 = 0;
    const int n = 400;
    for (int e = 0; e < n; ++e) {
      const double dur = game.episode(brain).duration() / 10.0;
      sum += dur;
      sum2 += dur * dur;
    }
    const double m = sum / n;
    return std::pair<double, double>{m, std::sqrt((sum2 / n - m * m) / (n - 1))};
  };
  const auto f43 = mean_se(Team4v3{}, Q16_16{}), d43 = mean_se(Team4v3{}, RealD{});
  const auto f54 = mean_se(Team5v4{}, Q16_16{}), d54 = mean_se(Team5v4{}, RealD{});
  CAPTURE(f43.first, d43.first, f54.first, d54.first);
  CHECK(std::abs(f43.first - d43.first) < 4 * std::hypot(f43.second, d43.second));
  CHECK(std::abs(f54.first - d54.first) < 4 * std::hypot(f54.second, d54.second));
  CHECK(f43.first > 4.0);  // the hand-coded keepers hold 4v3 and 5v4 about 5.5 s (2,000 episodes: README)
  CHECK(f54.first > 4.0);
}
