// The double dynamics and kinematics kernels of 3 joint(s) (kernels.hxx).
#include "kernels.hxx"

namespace ismc {
ISMC_INSTANTIATE_KERNELS(3)
}  // namespace ismc
