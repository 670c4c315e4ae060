// SPDX-License-Identifier: MIT
// check_balance.cpp: the README's `Balance` (extracted from README.md, "Your own task") is CartPole-v1 as chatrl's
// Cartpole domain implements it: the same starts and, under the same actions (its PD demonstrator's, slips
// included), the same state after every step and the same failures, bit for bit in Q8.24 and in Real<double>.
// Exits 1 on the first difference.
#include "balance.hpp"

#include "chatrl/domains/cartpole/cartpole.hpp"
#include "chatrl/domains/cartpole/demonstrators.hpp"
#include "chatrl/host/real.hpp"

#include <cstdio>

namespace cp = chatrl::domains::cartpole;

template <class S>
int compare(const char* label) {
  chatrl::Pcg32 r1(7, 7), r2(7, 7), actions(8, 8);
  Balance<S> mine;
  cp::CartPole<S> lib;
  const cp::LinearController<S> pd(cp::Demonstrator::pd);
  long steps = 0, episodes = 0;
  for (int e = 0; e < 200; ++e, ++episodes) {
    mine.reset(r1);
    lib.reset(r2);
    for (std::uint32_t t = 0; t < cp::MAX_EPISODE_STEPS; ++t, ++steps) {
      if (mine.observation() != lib.observation()) {
        std::printf("%s: episode %d step %u: the states differ\n", label, e, t);
        return 1;
      }
      // The PD demonstrator with 5 % slips: long episodes near balance, as well as falls.
      const std::size_t a = pd.act(lib.observation(), actions);
      const bool f1 = mine.transition(a).terminal, f2 = lib.step(a);
      if (f1 != f2) {
        std::printf("%s: episode %d step %u: failure %d against %d\n", label, e, t, f1, f2);
        return 1;
      }
      if (f1) break;
    }
  }
  std::printf("%s: %ld steps of %ld episodes identical\n", label, steps, episodes);
  return 0;
}

int main() { return compare<cp::State>("Q8.24") | compare<chatrl::RealD>("Real<double>"); }
