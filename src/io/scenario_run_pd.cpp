// Scenario runs of the PdGravity controller (control/pd_gravity.hpp) for every joint count.
#include "ismc/control/pd_gravity.hpp"
#include "ismc/model/dispatch.hpp"
#include "scenario_internal.hpp"

namespace ismc::scenario_detail {

ScenarioResult run_pd(const Scenario& sc, const std::string& csv_path) {
  return with_dof(sc.dof(), [&](auto dof) {
    constexpr int N = decltype(dof)::value;
    return run_with<N, PdGravity<double, N>>(sc, csv_path);
  });
}

}  // namespace ismc::scenario_detail
