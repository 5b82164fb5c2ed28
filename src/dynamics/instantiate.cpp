// The double kernels of 1 to 7 joints, compiled once for the host (the extern template declarations at the
// end of each kernel's header keep every other file from compiling them again). The firmware, which runs
// float, instantiates and inlines its own.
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
ISMC_INSTANTIATE_KERNELS(1)
ISMC_INSTANTIATE_KERNELS(2)
ISMC_INSTANTIATE_KERNELS(3)
ISMC_INSTANTIATE_KERNELS(4)
ISMC_INSTANTIATE_KERNELS(5)
ISMC_INSTANTIATE_KERNELS(6)
ISMC_INSTANTIATE_KERNELS(7)
#undef ISMC_INSTANTIATE_KERNELS

}  // namespace ismc
