// SPDX-License-Identifier: MIT
// keepaway_teams.cpp: `chat-bench eval|learn --domain keepaway` for the team sizes other than 3v2 on 20 m (4v3 and
// 5v4 on 20 m; 3v2, 4v3 and 5v4 on 30 m): keepaway_commands.cpp compiled a second time with
// CHATRL_BENCH_KEEPAWAY_TEAMS defined, so its runners are instantiated for those sizes in a unit of their own and the
// 3v2 unit holds no other size (with all six in one unit GCC's unit-wide inlining compiled the 3v2 simulator
// differently: 42,731 host instructions per cycle against 42,190 without the option, bench/host-insn-count.sh;
// 42,472 split so). keepaway_eval and keepaway_learn hand a run with --keepers/--takers/--region other than 3/2/20
// to keepaway_team_eval / keepaway_team_learn.
#define CHATRL_BENCH_KEEPAWAY_TEAMS
#include "keepaway_commands.cpp"
