#pragma once
/// @file
/// The ISMC gains the paper prints for the IUST 6R arm, the one definition of those numbers in C++:
/// - Table 5, point-to-point motion (Section 6.2.1): lambda = 10, f_b = 10 (joints 1-4) and 50 (5-6),
///   alpha = 2, beta = 10, gamma = 0.01, eps = 0.5;
/// - Table 6, trajectory tracking (Section 6.2.2): the same with f_b = 100 (joints 1-4) and 150 (5-6).
/// The firmware boots with Table 6 (firmware/app/config.hpp). The example scenarios carry the same numbers as
/// text (examples/iust6r_ptp.yaml: Table 5, examples/iust6r_track.yaml: Table 6); tests/control/
/// paper_gains_test.cpp reads both files and fails when either side changes without the other.
/// Units as in IsmcParams (control/ismc.hpp): lambda and gamma 1/s, f_b and alpha rad/s^2, beta and eps rad/s.
///
/// MCU-safe: header-only, no heap, no exceptions.

#include <cstddef>

#include "ismc/control/ismc.hpp"

namespace ismc::paper {

/// One set of ISMC gains for the six joints (index 0 = joint 1).
struct IsmcGains6 {
  double lambda[6];
  double f_b[6];
  double alpha[6];
  double beta[6];
  double gamma[6];
  double eps[6];
};

/// Table 5: the 6R point-to-point case of Section 6.2.1.
inline constexpr IsmcGains6 kTable5 = {
    {10, 10, 10, 10, 10, 10},
    {10, 10, 10, 10, 50, 50},
    {2, 2, 2, 2, 2, 2},
    {10, 10, 10, 10, 10, 10},
    {0.01, 0.01, 0.01, 0.01, 0.01, 0.01},
    {0.5, 0.5, 0.5, 0.5, 0.5, 0.5},
};

/// Table 6: the 6R tracking case of Section 6.2.2.
inline constexpr IsmcGains6 kTable6 = {
    {10, 10, 10, 10, 10, 10},
    {100, 100, 100, 100, 150, 150},
    {2, 2, 2, 2, 2, 2},
    {10, 10, 10, 10, 10, 10},
    {0.01, 0.01, 0.01, 0.01, 0.01, 0.01},
    {0.5, 0.5, 0.5, 0.5, 0.5, 0.5},
};

/// The gains as IsmcParams in S (each value rounded once from its double).
template <typename S> IsmcParams<S, 6> ismc_params(const IsmcGains6& g) noexcept {
  IsmcParams<S, 6> p;
  for (int i = 0; i < 6; ++i) {
    const auto k = static_cast<std::size_t>(i);
    p.lambda(i) = static_cast<S>(g.lambda[k]);
    p.f_b(i) = static_cast<S>(g.f_b[k]);
    p.alpha(i) = static_cast<S>(g.alpha[k]);
    p.beta(i) = static_cast<S>(g.beta[k]);
    p.gamma(i) = static_cast<S>(g.gamma[k]);
    p.eps(i) = static_cast<S>(g.eps[k]);
  }
  return p;
}

}  // namespace ismc::paper
