// SPDX-License-Identifier: MIT
// bench/asking.hpp: the demonstrator is asked only where the model is unsure offline and no source is trusted
// online, within the budget; the pairs it gives wait for the refit and join the demonstration in order.
#include <catch2/catch.hpp>

#include "asking.hpp"

#include "chatrl/fixed.hpp"
#include "chatrl/host/real.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace {

using chatrl::Q16_16;
using namespace chatrl::bench;

/// A model that says action 1 with a confidence the test sets.
struct FixedModel : HostModel {
  double conf = 0.5;
  void predict_raw(const std::int32_t*, std::size_t& a, std::int32_t& c) const override {
    a = 1;
    c = static_cast<std::int32_t>(conf * (1 << 30));
  }
  void predict_double(const double*, std::size_t& a, double& c) const override {
    a = 1;
    c = conf;
  }
};

using Obs = std::array<Q16_16, 2>;
/// A persona that answers 0 and counts its answers.
struct ToyTask {
  struct Persona {
    int* answers;
    std::size_t answer(const Obs&) {
      ++*answers;
      return 0;
    }
  };
  static void row(const Obs& x, std::vector<double>& out) {
    for (const auto& v : x) out.push_back(v.to_double());
  }
};
using Ref = ModelRef<chatrl::Probability, 2, 2>;
using Asker = runner::Asker<ToyTask, Ref>;
using C = std::array<Q16_16, 2>;

}  // namespace

TEST_CASE("asking: only an unsure model in a state no source is trusted in, within the budget", "[bench][asking]") {
  FixedModel model;
  int answers = 0;
  Asker asker({3, 0.5, 2}, model, 0.8, {&answers});
  const Obs x{Q16_16::from_int(1), Q16_16::from_int(2)};
  std::size_t a = 9;
  // No source has a positive confidence yet: every state is untrusted; the model (0.5 < 0.8) is unsure.
  CHECK(asker.answer(x, C{Q16_16{}, Q16_16{}}, a));
  CHECK(a == 0);
  // The largest confidence seen becomes 10; a state at 6 (> 0.5 x 10) is trusted: no question.
  CHECK_FALSE(asker.answer(x, C{Q16_16::from_int(10), Q16_16::from_int(2)}, a));
  CHECK_FALSE(asker.answer(x, C{Q16_16::from_int(6), Q16_16::from_int(1)}, a));
  // A state at 4 is not; but a sure model (0.9 >= 0.8) is not asked about either.
  model.conf = 0.9;
  CHECK_FALSE(asker.answer(x, C{Q16_16::from_int(4), Q16_16::from_int(1)}, a));
  model.conf = 0.5;
  CHECK_FALSE(asker.refit_due());  // one pair waits, the batch is two
  CHECK(asker.answer(x, C{Q16_16::from_int(4), Q16_16::from_int(1)}, a));
  CHECK(asker.refit_due());
  Demonstration d;
  d.x = {7, 8};
  d.action = {1};
  d.episode = {0};
  asker.drain_into(d, 5);
  CHECK(d.rows() == 3);
  CHECK(d.x == std::vector<double>{7, 8, 1, 2, 1, 2});
  CHECK(d.action == std::vector<int>{1, 0, 0});
  CHECK(d.episode == std::vector<long long>{0, 5, 5});
  CHECK_FALSE(asker.refit_due());
  // The third and last question; then the budget is spent, and a single waiting pair is refit-due at once.
  CHECK(asker.answer(x, C{Q16_16{}, Q16_16{}}, a));
  CHECK(asker.refit_due());
  CHECK_FALSE(asker.answer(x, C{Q16_16{}, Q16_16{}}, a));
  CHECK(asker.asked() == 3);
  CHECK(answers == 3);
  CHECK(asker.refits() == 1);
}

TEST_CASE("asking: a RefitModel answers with the model it holds now", "[bench][asking]") {
  auto first = std::make_unique<FixedModel>();
  first->conf = 0.25;
  runner::RefitModel refit(std::move(first));
  std::size_t a = 0;
  double c = 0;
  refit.predict_double(nullptr, a, c);
  CHECK(c == 0.25);
  auto second = std::make_unique<FixedModel>();
  second->conf = 0.75;
  refit.replace(std::move(second));
  refit.predict_double(nullptr, a, c);
  CHECK(c == 0.75);
  std::int32_t raw = 0;
  refit.predict_raw(nullptr, a, raw);
  CHECK(raw == static_cast<std::int32_t>(0.75 * (1 << 30)));
}
