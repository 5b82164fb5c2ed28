#pragma once
/// @file
/// Forward dynamics of eq. (3.1): qdd = M(q)^-1 (tau - c(q, qd) - g(q)), by one Newton-Euler pass for c + g,
/// the composite-rigid-body M and a fixed-size Cholesky factorisation. Result in data.qdd.

#include <cmath>

#include "ismc/core/status.hpp"
#include "ismc/dynamics/bias.hpp"
#include "ismc/dynamics/mass_matrix.hpp"

namespace ismc {

/// Returns Status::singular_matrix if M is not positive definite, Status::non_finite_output if the result is
/// not finite; data.qdd is valid only on Status::ok.
template <typename S, int N>
Status forward_dynamics(const Model<S, N>& model, Data<S, N>& data, const VecN<S, N>& q, const VecN<S, N>& qd,
                        const VecN<S, N>& tau) noexcept {
  bias(model, data, q, qd);                 // also leaves data.R_rel at q
  detail::mass_matrix_cached(model, data);  // so the CRBA reuses the rotations (no second sin/cos pass)
  data.llt.compute(data.M);
  if (data.llt.info() != Eigen::Success) return Status::singular_matrix;
  data.qdd = data.llt.solve(tau - data.nle);
  if (!data.qdd.allFinite()) return Status::non_finite_output;
  return Status::ok;
}

}  // namespace ismc

// On the host, the double kernels of 1 to 7 joints are compiled once, in the library
// (src/dynamics/kernels_<N>.cpp), not in every file that calls them (build time, docs/PERFORMANCE.md).
#if defined(ISMC_EXTERN_TEMPLATES)
namespace ismc {
#define ISMC_EXTERN_FORWARD_DYNAMICS(N) \
  extern template Status forward_dynamics<double, N>(const Model<double, N>&, Data<double, N>&,             \
                                                     const VecN<double, N>&, const VecN<double, N>&,         \
                                                     const VecN<double, N>&) noexcept;
ISMC_EXTERN_FORWARD_DYNAMICS(1)
ISMC_EXTERN_FORWARD_DYNAMICS(2)
ISMC_EXTERN_FORWARD_DYNAMICS(3)
ISMC_EXTERN_FORWARD_DYNAMICS(4)
ISMC_EXTERN_FORWARD_DYNAMICS(5)
ISMC_EXTERN_FORWARD_DYNAMICS(6)
ISMC_EXTERN_FORWARD_DYNAMICS(7)
#undef ISMC_EXTERN_FORWARD_DYNAMICS
}  // namespace ismc
#endif
