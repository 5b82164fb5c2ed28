// The double dynamics and kinematics kernels of 7 joint(s) (kernels.hxx).
#include "kernels.hxx"

namespace ismc {
ISMC_INSTANTIATE_KERNELS(7)
}  // namespace ismc
