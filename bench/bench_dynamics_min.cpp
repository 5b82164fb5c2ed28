// ismc's rigid-body algorithms timed as the minimum over many trials: on a shared machine the minimum of
// repeated timings is the figure least disturbed by other jobs (the means of bench_dynamics move by 10-20 %
// between runs there, too much to see a change of a few percent in one algorithm). Used to compare two
// builds of the library (before and after a change to dynamics/ or kinematics/), one after the other:
//   build/bin/bench_dynamics_min            (prints ns per call for iust6r and puma560)
// Each figure is the smallest of 40 trials of 200,000 calls; the state moves by 1e-12 rad per call so that
// nothing is hoisted out of the loop. No Google Benchmark machinery: a plain loop and steady_clock.
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "ismc/dynamics/bias.hpp"
#include "ismc/dynamics/forward_dynamics.hpp"
#include "ismc/dynamics/mass_matrix.hpp"
#include "ismc/dynamics/rnea.hpp"
#include "ismc/model/builtin.hpp"

namespace {

template <class F> double min_ns_per_call(F&& f) {
  constexpr int kTrials = 40, kCalls = 200000;
  double best = 1e300;
  for (int t = 0; t < kTrials; ++t) {
    const auto a = std::chrono::steady_clock::now();
    for (int i = 0; i < kCalls; ++i) f();
    const auto b = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double, std::nano>(b - a).count() / kCalls);
  }
  return best;
}

}  // namespace

int main() {
  using namespace ismc;
  std::printf("minimum over 40 trials of 200,000 calls, ns per call\n");
  for (const char* name : {"iust6r", "puma560"}) {
    const Model<double, 6> m = builtin_model(name)->model<double, 6>();
    Data<double, 6> data(m);
    VecN<double, 6> q, qd, qdd;
    q << 0.1, -0.2, 0.3, 0.4, -0.5, 0.6;
    qd = 2.0 * q;
    qdd = 3.0 * q;
    volatile double sink = 0.0;
    const double rnea_ns = min_ns_per_call([&] {
      sink = rnea(m, data, q, qd, qdd)(5);
      q(0) += 1e-12;
    });
    const double bias_ns = min_ns_per_call([&] {
      sink = bias(m, data, q, qd)(5);
      q(0) += 1e-12;
    });
    const double mass_ns = min_ns_per_call([&] {
      sink = mass_matrix(m, data, q)(5, 5);
      q(0) += 1e-12;
    });
    const double fd_ns = min_ns_per_call([&] {
      forward_dynamics(m, data, q, qd, qdd);
      sink = data.qdd(5);
      q(0) += 1e-12;
    });
    const double rot_ns = min_ns_per_call([&] {
      detail::update_joint_rotations(m, data, q);
      sink = data.R_rel[5](0, 0);
      q(0) += 1e-12;
    });
    std::printf("%-8s rnea %6.1f  bias %6.1f  mass %6.1f  fd %6.1f  joint rotations %5.1f\n", name, rnea_ns,
                bias_ns, mass_ns, fd_ns, rot_ns);
  }
  return 0;
}
