// SPDX-License-Identifier: MIT
// keepaway/spec.hpp: the constants of Keepaway, N keepers against M takers on an L x L m region (Team; 3v2 on
// 20 m x 20 m by default, Stone, Kuhlmann, Taylor & Liu 2006),
// with the RoboCup soccer server's physics of the two rule sets chatrl reproduces: `v19` (rcssserver 19.0.0
// defaults, the configuration of every real-system measurement in the research notes) and `y2003` (server
// 9.4.5, the CHAT paper's). Units: metres, cycles of 100 ms, radians inside the simulator, degrees in the
// state variables. Every constant cites its source; all are constexpr, so a Fixed build holds no float code.
#pragma once

#include <cstddef>
#include <cstdint>

namespace chatrl::domains::keepaway {

/// The team and field sizes of a Keepaway game: Keepers keepers against Takers takers on a RegionM x RegionM m
/// square (KA keepaway.sh --keepers, --takers, --ka_length = --ka_width). Players 0..Keepers-1 are the keepers,
/// the rest the takers. The state is the framework's keeperStateVars (WorldModelKeepaway.cc), 4 N + 2 M - 3
/// variables in this order; each block's first index is an *_AT constant. The framework's tile widths need
/// N >= 3 and M >= 2 (keeperStateRangesAndResolutions).
template <int Keepers = 3, int Takers = 2, int RegionM = 20>
struct Team {
  static_assert(Keepers >= 3 && Takers >= 2, "the framework's state and tile widths need 3+ keepers and 2+ takers");
  static_assert(Keepers <= 11 && Takers <= 11, "a soccer server team has at most 11 players");
  static_assert(RegionM >= 10 && RegionM <= 60, "the region must fit the 105 m x 68 m field with room for GetOpen");
  static constexpr int NUM_KEEPERS = Keepers;
  static constexpr int NUM_TAKERS = Takers;
  static constexpr int NUM_PLAYERS = Keepers + Takers;
  static constexpr int REGION_M = RegionM;
  static constexpr std::size_t NUM_ACTIONS = static_cast<std::size_t>(Keepers);  ///< Hold + a pass per teammate
  static constexpr std::size_t NUM_STATE_VARS = static_cast<std::size_t>(4 * Keepers + 2 * Takers - 3);
  // keeperStateVars' blocks: dist(K1, C); dist(K1, K_i), i = 2..N; dist(K1, T_j), j = 1..M; dist(K_i, C);
  // dist(T_j, C); min_j dist(K_i, T_j); min_j angle at K1 between K_i and T_j.
  static constexpr std::size_t K1_K_AT = 1;
  static constexpr std::size_t K1_T_AT = K1_K_AT + (NUM_ACTIONS - 1);
  static constexpr std::size_t K_C_AT = K1_T_AT + static_cast<std::size_t>(Takers);
  static constexpr std::size_t T_C_AT = K_C_AT + (NUM_ACTIONS - 1);
  static constexpr std::size_t K_T_MIN_AT = T_C_AT + static_cast<std::size_t>(Takers);
  static constexpr std::size_t K_ANG_MIN_AT = K_T_MIN_AT + (NUM_ACTIONS - 1);
  static_assert(K_ANG_MIN_AT + (NUM_ACTIONS - 1) == NUM_STATE_VARS, "the blocks tile the state");

  /// Half the region's side, metres (the region is centred on the origin).
  template <class S>
  static constexpr S half_region_m() noexcept {
    return S::from_ratio(RegionM, 2);
  }
  /// GetOpen's grid step: 5 x 5 points over the region less a 15 % border, 0.7 L / 4 (3.5 m on 20 m).
  template <class S>
  static constexpr S getopen_grid_m() noexcept {
    return S::from_ratio(7 * RegionM, 40);
  }
};

/// The framework's default game and chatrl's until issue 20: 3 keepers, 2 takers, 20 m x 20 m.
using Team3v2 = Team<3, 2, 20>;

// The 3v2 counts under their old names (every spelling without a team means Team3v2).
inline constexpr int NUM_KEEPERS = Team3v2::NUM_KEEPERS;
inline constexpr int NUM_TAKERS = Team3v2::NUM_TAKERS;
inline constexpr int NUM_PLAYERS = Team3v2::NUM_PLAYERS;  ///< players 0..2 keepers, 3..4 takers
inline constexpr std::size_t NUM_ACTIONS = Team3v2::NUM_ACTIONS;        ///< Hold, Pass1, Pass2 (KA KeepawayPlayer.cc)
inline constexpr std::size_t NUM_STATE_VARS = Team3v2::NUM_STATE_VARS;  ///< KA WorldModel::keeperStateVars for 3v2
static_assert(NUM_ACTIONS == 3 && NUM_STATE_VARS == 13, "3v2: Hold, Pass1, Pass2 and 13 state variables");
inline constexpr int CYCLES_PER_SECOND = 10;                  ///< rcssserver simulator_step 100 ms
inline constexpr std::int64_t CYCLES_PER_HOUR = 36000;

/// Rule set: `v19` = rcssserver 19 defaults (project default), `y2003` = rcssserver 9.4.5 (CHAT paper).
enum class Era : std::uint8_t { v19, y2003 };

constexpr const char* to_string(Era e) noexcept {
  switch (e) {
    case Era::v19: return "v19";
    case Era::y2003: return "2003";
  }
  return "invalid era";
}

/// Physical constants shared by both eras (rcssserver param.h / serverparam.cpp; research notes 2.1), as S.
template <class S>
struct Phys {
  static constexpr S PI = S::from_double(3.14159265358979323846);
  static constexpr S TWO_PI = S::from_double(6.28318530717958647692);
  static constexpr S DEG_PER_RAD = S::from_double(57.295779513082320877);
  static constexpr S RAD_PER_DEG = S::from_double(0.017453292519943295769);

  static constexpr S PLAYER_SIZE_M = S::from_double(0.3);       // server player_size
  static constexpr S BALL_SIZE_M = S::from_double(0.085);       // server ball_size
  static constexpr S KICKABLE_MARGIN_M = S::from_double(0.7);   // server kickable_margin
  static constexpr S KICKABLE_AREA_M = S::from_double(1.085);   // player_size + ball_size + kickable_margin
  static constexpr S PLAYER_DECAY = S::from_double(0.4);        // server player_decay
  static constexpr S BALL_DECAY = S::from_double(0.94);         // server ball_decay
  static constexpr S DASH_POWER_RATE = S::from_double(0.006);   // server dash_power_rate
  static constexpr S KICK_POWER_RATE = S::from_double(0.027);   // server kick_power_rate
  static constexpr S MAX_POWER = S::from_int(100);              // server maxpower (minpower -100)
  static constexpr S PLAYER_ACCEL_MAX = S::from_double(1.0);    // server player_accel_max
  static constexpr S BALL_ACCEL_MAX = S::from_double(2.7);      // server ball_accel_max
  static constexpr S PLAYER_RAND = S::from_ratio(1, 10);         // server player_rand (movement and turn noise)
  static constexpr S BALL_RAND = S::from_double(0.05);          // server ball_rand
  static constexpr S INERTIA_MOMENT = S::from_double(5.0);      // server inertia_moment
  static constexpr S BALL_PLAYER_MIN_M = S::from_double(0.385); // ball_size + player_size: collision distance
  static constexpr S PLAYER_PLAYER_MIN_M = S::from_double(0.6); // 2 * player_size
  static constexpr S COLLISION_EPS_M = S::from_double(0.001);   // separation slack after a collision push
  static constexpr S COLLISION_BOUNCE = S::from_double(-0.1);   // rcssserver: v *= -0.1 after a collision
};

/// The rule set in force: the values that differ between rcssserver 9.4.5 and 19 (research notes 1, 2.1).
template <class S>
struct Rules {
  Era era;
  S ball_speed_max;       ///< m/cycle: 2.7 (9.4.5) / 3.0 (v12+, NEWS [12.0.0])
  S player_speed_max;     ///< m/cycle: 1.2 (9.4.5) / 1.05 (v13+); never binding (top speed 1.0)
  S kick_rand;            ///< kick noise: 0 (9.4.5) / 0.1 (v12+)
  bool polar_noise;       ///< movement noise: rectangular (9.4.5) / polar (v12+)
  int turnover_cycles;    ///< taker-possession cycles for `t`: 5 (9.4.5) / 4 (v10.0.4+)
  S possession_radius_m;  ///< referee's possession radius: see README (9.4.5 value not recoverable)
  bool quantised_vision = true;  ///< players see the ball through the server's visual quantisation (README)
  bool noise = true;             ///< movement, turn and kick noise (off only for closed-form tests)
  /// Players see every 150 ms (rcssserver send_step, both eras): a fresh see in two cycles of three, the
  /// third predicted from the last belief and the player's own kick (UvA world model). On by default (the real
  /// server's cadence; with the framework's interceptClose it meets the calibration bands); false = a fresh see
  /// every cycle.
  bool see_cadence = true;
  /// With the cadence: a passer says the ball it predicts after its kick, heard by its teammates next cycle
  /// (KA KeepawayPlayer::makeSayMessage, hear_decay 1).
  bool say_passes = true;
  /// The keeper with the ball also sees the other players through the visual quantisation (distance and
  /// direction as for the ball; their velocities and bodies exactly) and decides and passes on that view:
  /// its state variables come from what it sees, as in the framework's world model. Off by default (README,
  /// "Perception").
  bool see_players = false;
  /// With the cadence: a taker that believes the ball within another player's kickable distance believes it
  /// still (velocity 0) until its next see, so its next unseen cycle predicts the ball where it was, not rolled
  /// out. Modelled on the framework's world model, which zeroes the ball's velocity in its per-cycle update when
  /// the ball, rolled on, is within the nearest opponent's kick distance (WorldModel::updateDynamicObjectForNextCycle);
  /// widened here to any other player and the ball as believed, the variant chosen on seed 7 among five
  /// (domains/keepaway/README.md, "Episode by episode against the real server"). Off by default: it changes every
  /// Keepaway result, so it is not yet the default.
  bool held_ball_belief = false;

  static constexpr Rules make(Era e) noexcept {
    if (e == Era::y2003) {
      // NEWS [10.0.4]: before the fix the referee's possession radius was "too small"; chatrl takes
      // player_size + kickable_margin = 1.0 m (the ball radius left out), see domains/keepaway/README.md.
      return Rules{e, S::from_ratio(27, 10), S::from_ratio(12, 10), S{}, false, 5, S::one(), true, true};
    }
    return Rules{e, S::from_int(3), S::from_ratio(105, 100), S::from_ratio(1, 10), true, 4, Phys<S>::KICKABLE_AREA_M,
                 true, true};
  }
};

/// Keeper and taker skill constants of the framework (KA PlayerSettings.cc compiled defaults, BasicPlayer.cc).
template <class S>
struct Skill {
  static constexpr S PASS_END_SPEED = S::from_double(1.2);         // PlayerSettings pass_end_speed, m/cycle
  static constexpr S WHEN_TO_TURN_RAD = S::from_double(0.12217304763960307);  // player_when_to_turn 7 deg
  static constexpr int INTERCEPT_HORIZON = 30;                     // player_when_to_intercept, cycles
  static constexpr S KEEPER_HOLD_RATIO = S::from_double(0.7);      // holdBall(0.7): spot 0.875 m
  static constexpr S TAKER_HOLD_RATIO = S::from_double(0.3);       // holdBall(0.3): spot 0.595 m
  static constexpr S REPOSITION_RATIO = S::from_double(0.16);      // kickTo reposition: 0.497 m
  static constexpr S HOLD_TAKER_NEAR_M = S::from_int(5);           // holdBall: taker within 5 m
  static constexpr S HOLD_ROTATE_RAD = S::from_double(0.78539816339744830962);  // +-45 deg
  static constexpr S HOLD_TURN_TOL_M = S::from_double(0.3);
  static constexpr S HOLD_STAY_M = S::from_double(0.92225);        // 0.85 * 1.085
  static constexpr S PASS_POWER_SLACK = S::from_double(1.05);      // one-kick pass if power <= 105 %
  static constexpr S PASS_POWER_SLACK_PRESSED = S::from_double(1.3);  // ... or 130 % with a taker within 2 m
  static constexpr S PASS_PRESSED_M = S::from_int(2);
  static constexpr S MAX_KICK_FRACTION = S::from_double(0.85);     // max-power kick if it gives > 0.85 * 2.7
  static constexpr S FREEZE_SPEED = S::from_ratio(1, 10);           // kickBallCloseToBody: freeze above 0.1
  static constexpr S GOAL_X_M = S::from_double(52.5);              // holdBall turns toward the far goal
  static constexpr S GETOPEN_CONE_RATIO = S::from_double(0.3);     // pass-cone half-width ratio
  static constexpr S GETOPEN_DEADBAND_M = S::from_double(1.5);
  static constexpr S MOVE_MAX_STEP_M = S::from_double(1.2);        // moveToPos: along distance capped at 1.2
  static constexpr S HAND_HOLD_DIST_M = S::from_int(5);            // hand-coded: hold if T1 > 5 m
  static constexpr S HAND_HOLD_SCORE = S::from_int(90);            // alpha
  static constexpr std::int32_t HAND_DIST_WEIGHT = 4;              // beta
  // BasicPlayer::interceptClose and predictCommandToInterceptBall
  static constexpr int CLOSE_INTERCEPT_CYCLES = 3;                 // interceptClose when the ball is < 3 cycles away
  static constexpr S CLOSE_TURN_RAD = S::from_double(0.43633231299858239);  // 25 deg: body "facing" its angle 0
  static constexpr S CLOSE_REACH_FRACTION = S::from_double(0.95);  // a dash must end within 0.95 kickable
  static constexpr S CLOSE_KEEP_FRACTION = S::from_double(0.8);    // a turn keeps the ball within 0.8 kickable
  static constexpr S CLOSE_OPPONENT_M = S::from_int(3);            // an opponent this close: dash, do not turn
  static constexpr S INTERCEPT_STAND_M = S::from_double(0.5);      // rolled-out position this close: no move
  // KeepawayPlayer::taker with 3+ takers: markMostOpenOpponent -> mark(o, 4.0, MARK_BALL) (BasicPlayer.cc)
  static constexpr S MARK_DIST_M = S::from_int(4);                  // marking point 4 m from o toward the ball
  static constexpr S MARK_TURN_M = S::from_int(2);                  // within 2 m of it: turn, do not move
  static constexpr S MARK_FACE_RAD = S::from_double(1.3962634015954636);  // the turn: 80 deg off o's direction
  static constexpr S MARK_WHEN_TO_TURN_RAD = S::from_double(0.43633231299858239);  // moveToPos(.., 25 deg, 3.0)
  static constexpr S MARK_DIST_BACK_M = S::from_int(3);
};

}  // namespace chatrl::domains::keepaway
