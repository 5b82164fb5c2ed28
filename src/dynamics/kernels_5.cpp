// The double dynamics and kinematics kernels of 5 joint(s) (kernels.hxx).
#include "kernels.hxx"

namespace ismc {
ISMC_INSTANTIATE_KERNELS(5)
}  // namespace ismc
