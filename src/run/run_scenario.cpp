// Running a scenario (run/run.hpp): the law of the registry for the scenario's joint count, the host's stage
// in the simulator's closed loop, the metrics and the trace in memory.
#include <chrono>
#include <optional>
#include <stdexcept>
#include <variant>

#include <fmt/format.h>

#include "ismc/control/dispatch.hpp"
#include "ismc/run/run.hpp"
#include "ismc/sim/law_stage.hpp"

namespace ismc {

namespace {

/// The controller's parameters: the defaults of its table, then the scenario's (already range-checked by
/// the reader).
template <typename P> P resolved_params(const Scenario& sc) {
  P params;
  for (const ControllerSetting& s : sc.controller_params) {
    for (int j = 0; j < P::dof; ++j) {
      const ParamCheck c = set_param(params, s.name, j, s.values[static_cast<std::size_t>(j)]);
      if (!c.ok()) throw std::logic_error(fmt::format("run_scenario: parameter {} of joint {} refused", s.name, j + 1));
    }
  }
  return params;
}

/// One run of controller C on N joints.
template <typename C> ScenarioResult run_with(const Scenario& sc, Trace* trace) {
  constexpr int N = C::dof;
  const auto* reference = std::get_if<JointTable<double, N>>(&sc.reference.table);
  if (reference == nullptr) throw std::logic_error("run_scenario: the scenario has no reference of its joint count");
  const Model<double, N> plant(sc.robot.params<N>());
  const Model<double, N> nominal(sc.nominal_robot.params<N>());  // the model without plant.perturb
  C controller(nominal, resolved_params<typename C::Params>(sc));
  const SimOptions<N> opt = sim_options<N>(sc);
  const char* bad = check_options(opt);
  if (bad[0] != '\0') throw std::logic_error(fmt::format("run_scenario: {}", bad));

  LawStage<C> stage(plant, controller, opt);
  std::optional<TraceRecorder<N>> recorder;
  if (trace != nullptr) {
    trace->reset(N, static_cast<std::size_t>(sc.expected_samples()));
    recorder.emplace(*trace);
  }
  const VecN<double, N> q0 = sc.initial_q.head<N>(), qd0 = sc.initial_qd.head<N>();
  const auto start = std::chrono::steady_clock::now();
  const SimResult<N> r = run_closed_loop<N>(plant, stage, *reference, q0, qd0, opt, recorder ? &*recorder : nullptr);
  const auto stop = std::chrono::steady_clock::now();

  ScenarioResult out;
  copy_result(r, out);
  out.wall_time_s = std::chrono::duration<double>(stop - start).count();
  return out;
}

}  // namespace

ScenarioResult run_scenario(const Scenario& sc, Trace* trace) {
  return visit_controller<double>(sc.controller, sc.dof(),
                                  [&](auto c) { return run_with<typename decltype(c)::type>(sc, trace); });
}

}  // namespace ismc
