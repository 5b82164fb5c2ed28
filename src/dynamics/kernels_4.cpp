// The double dynamics and kinematics kernels of 4 joint(s) (kernels.hxx).
#include "kernels.hxx"

namespace ismc {
ISMC_INSTANTIATE_KERNELS(4)
}  // namespace ismc
