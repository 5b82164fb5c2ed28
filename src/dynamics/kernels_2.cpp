// The double dynamics and kinematics kernels of 2 joint(s) (kernels.hxx).
#include "kernels.hxx"

namespace ismc {
ISMC_INSTANTIATE_KERNELS(2)
}  // namespace ismc
