// The IUST 6R arm of the paper (Section 5): the numbers and where they come from are in
// include/ismc/model/iust6r_table.hpp, the one definition the firmware's float model is built from too.
#include "builtin_models.hpp"
#include "ismc/model/iust6r_table.hpp"

namespace ismc::builtin {

RobotDescription iust6r() {
  const ModelParams<double, iust6r::kJoints> p = iust6r::params<double>();
  RobotDescription r;
  r.name = "iust6r";
  r.convention = p.convention;
  r.gravity = p.gravity;
  r.links.assign(p.links.begin(), p.links.end());
  return r;
}

}  // namespace ismc::builtin
