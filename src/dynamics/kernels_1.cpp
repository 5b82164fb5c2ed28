// The double dynamics and kinematics kernels of 1 joint(s) (kernels.hxx).
#include "kernels.hxx"

namespace ismc {
ISMC_INSTANTIATE_KERNELS(1)
}  // namespace ismc
