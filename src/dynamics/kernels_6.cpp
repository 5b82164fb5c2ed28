// The double dynamics and kinematics kernels of 6 joint(s) (kernels.hxx).
#include "kernels.hxx"

namespace ismc {
ISMC_INSTANTIATE_KERNELS(6)
}  // namespace ismc
