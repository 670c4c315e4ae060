// SPDX-License-Identifier: MIT
// keepaway_gphat_demo.cpp: CHAT on the MCU (issue 7): Keepaway 3v2 keepers (ChatKeepers: SMDP SARSA, the paper's
// alpha 0.05 / epsilon 0.1, PPR with phi0 = PhiD = 0.999 and a0 = Hold) reuse a GPHAT model exported by
// `chat-train fit --model gaussian` from a recorded demonstration. It first runs the header's check vectors
// through the fixed-point evaluator (the trainer's answers), then learns NUM_EPISODES episodes from seed SEED;
// each prints one line of integers: episode, duration in cycles, end cause (1 out, 2 taken), PPR branch
// counts so far (model, default action, explore, exploit), keeper 0's phi (raw Q1.30) and the FNV-1a checksum
// of keeper 0's weight table; then a final line. Host and Cortex-M print the same bytes
// (mcu:<cpu>:keepaway-gphat-demo). The model header is models/keepaway_gphat.hpp (committed, regenerated and
// diffed by ctest); -DCHATRL_KEEPAWAY_MODEL_HEADER="<path>" builds the same program with another header whose
// namespace is chatrl::models::keepaway_gphat (the "From demonstration to device" test does).
// RAM: three learners of 3 x 2^12 Q16.16 weights plus trace indices and the simulator, 243 KiB of .bss; flash
// 35 KiB (the 27 Gaussians 11 KiB, the check vectors 1.9 KiB); all static, nothing allocates. QEMU: 0.7 s.
#ifndef CHATRL_KEEPAWAY_MODEL_HEADER
#define CHATRL_KEEPAWAY_MODEL_HEADER "models/keepaway_gphat.hpp"
#endif
#include CHATRL_KEEPAWAY_MODEL_HEADER

#include <chatrl/checksum.hpp>
#include <chatrl/domains/keepaway/chat_agent.hpp>
#include <chatrl/domains/keepaway/players.hpp>
#include <chatrl/port/io.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace {

namespace ka = chatrl::domains::keepaway;
namespace gm = chatrl::models::keepaway_gphat;

constexpr std::uint64_t SEED = 20170519;
constexpr std::uint32_t NUM_EPISODES = 8;

using S = chatrl::Q16_16;
using Model = std::remove_cv_t<decltype(gm::model)>;
using Keepers = ka::ChatKeepers<chatrl::Q16_16, Model, std::size_t{1} << 12>;
using P = Keepers::P;

static_assert(gm::NUM_FEATURES == ka::NUM_STATE_VARS && gm::NUM_ACTIONS == ka::NUM_ACTIONS,
              "a Keepaway model: 13 state variables, Hold / Pass1 / Pass2");

Keepers keepers(Keepers::params_of(ka::ParamSet::paper),
                Keepers::ppr_params(Model::Confidence::from_raw(gm::info.threshold_raw),
                                    chatrl::convert<P>(Keepers::params_of(ka::ParamSet::paper).epsilon)),
                gm::model, SEED);
ka::Game<S> game(ka::Era::v19, SEED);

}  // namespace

int main() {
  std::uint32_t agree = 0;
  std::int64_t max_err = 0;
  for (std::size_t i = 0; i < gm::NUM_CHECKS; ++i) {
    std::array<S, gm::NUM_FEATURES> x{};
    for (std::size_t j = 0; j < gm::NUM_FEATURES; ++j) x[j] = S::from_raw(gm::check_input_raw[i][j]);
    const auto pred = gm::model.predict(x);
    if (pred.action == gm::check_action[i]) ++agree;
    std::int64_t err = static_cast<std::int64_t>(pred.confidence.raw()) - gm::check_confidence_raw[i];
    if (err < 0) err = -err;
    if (err > max_err) max_err = err;
  }
  chatrl::port::Line{}
      .text("model clusters ")
      .uint(gm::NUM_CLUSTERS)
      .text(" threshold_raw ")
      .sint(gm::info.threshold_raw)
      .text(" checks ")
      .uint(gm::NUM_CHECKS)
      .text(" agree ")
      .uint(agree)
      .text(" max_confidence_error_raw ")
      .sint(max_err)
      .end();

  std::int64_t total_cycles = 0;
  for (std::uint32_t episode = 1; episode <= NUM_EPISODES; ++episode) {
    const ka::EpisodeRecord r = game.episode(keepers);
    total_cycles += r.duration();
    const chatrl::PprCounts c = keepers.counts();
    chatrl::port::Line{}
        .text("episode ")
        .uint(episode)
        .text(" cycles ")
        .sint(r.duration())
        .text(" cause ")
        .uint(static_cast<std::uint32_t>(r.cause))
        .text(" model ")
        .uint(c.model)
        .text(" default ")
        .uint(c.default_action)
        .text(" explore ")
        .uint(c.explore)
        .text(" exploit ")
        .uint(c.exploit)
        .text(" phi_raw ")
        .sint(keepers.phi(0).raw())
        .text(" q ")
        .uint(chatrl::checksum(keepers.learner_of(0).q().table()))
        .end();
  }
  chatrl::port::Line{}
      .text("final episodes ")
      .uint(NUM_EPISODES)
      .text(" total_cycles ")
      .sint(total_cycles)
      .text(" checks_agree ")
      .uint(agree)
      .text(" q ")
      .uint(chatrl::checksum(keepers.learner_of(0).q().table()))
      .end();
  return agree == gm::NUM_CHECKS ? 0 : 1;
}
