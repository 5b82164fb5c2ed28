// Scenario runs of the ComputedTorque controller (control/computed_torque.hpp) for every joint count.
#include "ismc/control/computed_torque.hpp"
#include "ismc/model/dispatch.hpp"
#include "scenario_internal.hpp"

namespace ismc::scenario_detail {

ScenarioResult run_ctc(const Scenario& sc, const std::string& csv_path) {
  return with_dof(sc.dof(), [&](auto dof) {
    constexpr int N = decltype(dof)::value;
    return run_with<N, ComputedTorque<double, N>>(sc, csv_path);
  });
}

}  // namespace ismc::scenario_detail
