// SPDX-License-Identifier: MIT
// The learned-policy demonstrator (chatrl/train/learned_policy.hpp): a checkpoint is the weights of that moment,
// the validation games do not touch the training run, and the kept checkpoint is the best one validated.
#include <catch2/catch.hpp>

#include "chatrl/train/learned_policy.hpp"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace ka = chatrl::domains::keepaway;
namespace rec = chat_train::record;

std::uint32_t checksum_of(const rec::LearnedKeepers& k) {
  std::uint32_t c = 0;
  for (int i = 0; i < ka::NUM_KEEPERS; ++i) c = c * 31u + k.agent_of(i).checksum();
  return c;
}

/// Framework-parameter keepers trained in training_seed(seed)'s game for `hours`, with no checkpoint.
std::unique_ptr<rec::LearnedKeepers> plain_training(double hours, std::uint64_t seed) {
  auto k = std::make_unique<rec::LearnedKeepers>(rec::LearnedKeepers::params_of(ka::ParamSet::framework),
                                                 rec::training_seed(seed));
  auto game = std::make_unique<ka::Game<chatrl::Q16_16>>(ka::Era::v19, rec::training_seed(seed));
  const auto limit = static_cast<std::int64_t>(hours * static_cast<double>(ka::CYCLES_PER_HOUR));
  for (std::int64_t c = 0; c < limit;) c += game->episode(*k).duration();
  return k;
}

}  // namespace

TEST_CASE("copy_values_from takes the weight tables and nothing that changes them", "[tools][learned_policy]") {
  auto trained = plain_training(0.2, 7);
  auto copy = std::make_unique<rec::LearnedKeepers>(rec::LearnedKeepers::params_of(ka::ParamSet::framework), 99);
  REQUIRE(checksum_of(*copy) != checksum_of(*trained));
  copy->copy_values_from(*trained);
  CHECK(checksum_of(*copy) == checksum_of(*trained));
  for (int i = 0; i < ka::NUM_KEEPERS; ++i)
    CHECK(copy->learner_of(i).q().table() == trained->learner_of(i).q().table());
}

TEST_CASE("one checkpoint at the end is the plain training run's weights", "[tools][learned_policy]") {
  rec::LearnedSpec spec;
  spec.hours = 0.3;
  spec.check_hours = 0.3;  // the only check comes after the last training episode
  spec.check_episodes = 5;
  std::ostringstream err;
  rec::LearnedReport r;
  auto best = rec::train_keepers(spec, 3, ka::Era::v19, &err, &r);
  auto plain = plain_training(0.3, 3);
  CHECK(checksum_of(*best) == checksum_of(*plain));
  CHECK(r.best_hour >= 0.3);
  CHECK(r.best_validation_s > 0);
  CHECK(err.str().find("learned-policy: 0.30/0.30 simulated h") != std::string::npos);
}

TEST_CASE("the kept checkpoint is the best validated one, and validation does not move training",
          "[tools][learned_policy]") {
  rec::LearnedSpec spec;
  spec.hours = 0.6;
  spec.check_hours = 0.2;
  spec.check_episodes = 10;
  std::ostringstream err;
  rec::LearnedReport r;
  auto best = rec::train_keepers(spec, 5, ka::Era::v19, &err, &r);
  const std::vector<double>& v = r.validation_s;
  REQUIRE(v.size() == 3);
  CHECK(r.best_validation_s == std::max({v[0], v[1], v[2]}));
  const std::string log = err.str();
  CHECK(std::count(log.begin(), log.end(), '\n') == 3);  // one progress line a check
  // Validation plays a copy with a generator of its own, so the training run is the plain one episode for
  // episode: when the last check is the strict best, the kept weights are the plain run's final weights.
  auto plain = plain_training(0.6, 5);
  const bool last_best = v[2] > v[0] && v[2] > v[1];
  CHECK((checksum_of(*best) == checksum_of(*plain)) == last_best);
}
