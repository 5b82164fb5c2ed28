// The double kernels of one joint count, compiled once for the host (the extern template declarations at the
// end of each kernel's header keep every other file from compiling them again); src/dynamics/kernels_<N>.cpp
// instantiate them for N = 1..7, one joint count per file: in one file for all seven, GCC's inlining budget for
// the file runs out and the kernels come out up to 45 % slower (bench_dynamics, fkjac). The firmware, which
// runs float, instantiates and inlines its own. These files see the kernels without the extern declarations, so
// that each instantiated kernel inlines the ones it calls (jacobian its forward kinematics, forward dynamics its
// Newton-Euler and inertia passes) as a file that instantiates them implicitly does.
#pragma once
#undef ISMC_EXTERN_TEMPLATES
#include "ismc/dynamics/bias.hpp"
#include "ismc/dynamics/forward_dynamics.hpp"
#include "ismc/dynamics/mass_matrix.hpp"
#include "ismc/dynamics/rnea.hpp"
#include "ismc/kinematics/forward_kinematics.hpp"
#include "ismc/kinematics/jacobian.hpp"

namespace ismc {

#define ISMC_INSTANTIATE_KERNELS(N)                                                                                \
  template const VecN<double, N>& detail::rnea_impl<double, N>(const Model<double, N>&, Data<double, N>&,         \
                                                               const VecN<double, N>&, const VecN<double, N>&,   \
                                                               const VecN<double, N>&, double,                    \
                                                               const Vec6<double>*) noexcept;                     \
  template void detail::mass_matrix_cached<double, N>(const Model<double, N>&, Data<double, N>&) noexcept;        \
  template const MatN<double, N>& mass_matrix<double, N>(const Model<double, N>&, Data<double, N>&,               \
                                                         const VecN<double, N>&) noexcept;                        \
  template Status forward_dynamics<double, N>(const Model<double, N>&, Data<double, N>&, const VecN<double, N>&,  \
                                              const VecN<double, N>&, const VecN<double, N>&) noexcept;           \
  template void detail::update_joint_rotations<double, N>(const Model<double, N>&, Data<double, N>&,              \
                                                          const VecN<double, N>&) noexcept;                       \
  template const Pose<double>& forward_kinematics<double, N>(const Model<double, N>&, Data<double, N>&,           \
                                                             const VecN<double, N>&) noexcept;                    \
  template const Mat6N<double, N>& jacobian<double, N>(const Model<double, N>&, Data<double, N>&,                 \
                                                       const VecN<double, N>&) noexcept;

}  // namespace ismc
