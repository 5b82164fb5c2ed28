#pragma once
/// @file
/// The sampled-data closed loop, as on the real board, written once for every way a run is made: each sample
/// period a *sample stage* turns the plant's true state and the reference into a command and the torque the
/// drive applies (the host: sensors, controller, eq. (4.1) clip, sim/law_stage.hpp; processor-in-the-loop:
/// ADC counts to the firmware and its duties back, pil/pil.hpp), the torque is held while the plant
/// (sim/plant.hpp) is integrated over the period, and every sample is accumulated into the metrics
/// (sim/metrics.hpp) and handed to an optional observer (the run layer's trace, run/trace.hpp).
///
/// The loop is compiled once per joint count (src/sim/closed_loop.cpp, explicit instantiations for 1..7); a
/// stage and an observer are interfaces with one call per sample, so a new law or target adds only its stage.
/// The loop allocates nothing. A non-finite state, a stage failure (controller error, non-finite torque,
/// firmware fault) or a singular M stops the run with a status naming the time and the quantity.

#include <cstdio>
#include <type_traits>

#include "ismc/core/status.hpp"
#include "ismc/core/types.hpp"
#include "ismc/model/model.hpp"
#include "ismc/sim/metrics.hpp"
#include "ismc/sim/options.hpp"
#include "ismc/trajectory/joint_table.hpp"

namespace ismc {

/// What a sample stage produces for one sample (all N m, rad/s; per joint).
template <int N> struct StageOutput {
  VecN<double, N> u_cmd = VecN<double, N>::Zero();  ///< the command (controller torque, or the target's)
  VecN<double, N> u = VecN<double, N>::Zero();      ///< the torque applied to the plant (after eq. (4.1))
  VecN<double, N> corr = VecN<double, N>::Zero();   ///< correction part of the command (0 where not computed)
  VecN<double, N> s = VecN<double, N>::Zero();      ///< sliding variable
  VecN<double, N> lower = VecN<double, N>::Zero();  ///< eq. (4.1) bounds at the plant's speed
  VecN<double, N> upper = VecN<double, N>::Zero();
};

/// A stage's verdict on one sample: ok, or why the run stops (status, and the quantity as in SimResult).
struct StageStatus {
  SimStatus status = SimStatus::ok;
  Status controller_status = Status::ok;  ///< with SimStatus::controller_error
  const char* quantity = "";              ///< e.g. "u", "controller", a firmware fault name
  int joint = -1;                         ///< appended to quantity (counted from 1) when >= 0
  bool ok() const noexcept { return status == SimStatus::ok; }
};

/// The controller side of the loop. reset() is called once before the first sample.
template <int N> class SampleStage {
 public:
  virtual ~SampleStage() = default;
  virtual void reset() noexcept = 0;
  /// Sample k at time t: the plant's true (q, qd) and the reference in, the command and applied torque out.
  virtual StageStatus step(long k, double t, const VecN<double, N>& q, const VecN<double, N>& qd,
                           const JointSample<double, N>& ref, StageOutput<N>& out) noexcept = 0;
};

/// One sample as the observer sees it (the columns of trajectory.csv plus the reference acceleration).
template <int N> struct SampleRecord {
  double t = 0;
  VecN<double, N> q, qd, q_des, qd_des, qdd_des;
  const StageOutput<N>* stage = nullptr;  ///< u_cmd, u, corr, s, bounds of this sample
  Vec3<double> ee, ee_des;
};

/// Receives every sample that reached the plant (in order). Must not throw.
template <int N> class SampleObserver {
 public:
  virtual ~SampleObserver() = default;
  virtual void on_sample(const SampleRecord<N>& r) noexcept = 0;
};

template <int N> struct SimResult {
  SimStatus status = SimStatus::ok;
  Status controller_status = Status::ok;  ///< the controller's status when status == controller_error
  double fail_time_s = 0.0;               ///< time of the failure (s)
  char fail_quantity[24] = {0};           ///< e.g. "q3", "qd2", "u1", "M(q)" (joints counted from 1)
  Metrics<double, N> metrics{};
  long samples = 0;
  bool ok() const noexcept { return status == SimStatus::ok; }
};

namespace detail {
inline void set_quantity(char (&dst)[24], const char* name, int joint) noexcept {
  if (joint >= 0)
    std::snprintf(dst, sizeof dst, "%s%d", name, joint + 1);
  else
    std::snprintf(dst, sizeof dst, "%s", name);
}
}  // namespace detail

/// Runs the closed loop from (q0, qd0) for opt.duration_s: samples k = 0 .. K with K = ceil(duration / T),
/// the plant (plant_model, the true model) integrated between consecutive samples with the stage's applied
/// torque held. observer, if given, receives each sample.
template <int N>
SimResult<N> run_closed_loop(const Model<double, N>& plant_model, SampleStage<N>& stage,
                             const JointTable<double, N>& reference, const std::type_identity_t<VecN<double, N>>& q0,
                             const std::type_identity_t<VecN<double, N>>& qd0, const SimOptions<N>& opt,
                             SampleObserver<N>* observer = nullptr);

#define ISMC_CLOSED_LOOP_EXTERN(N)                                                                            \
  extern template SimResult<N> run_closed_loop<N>(const Model<double, N>&, SampleStage<N>&,                   \
                                                  const JointTable<double, N>&, const VecN<double, N>&,       \
                                                  const VecN<double, N>&, const SimOptions<N>&, SampleObserver<N>*);
ISMC_CLOSED_LOOP_EXTERN(1)
ISMC_CLOSED_LOOP_EXTERN(2)
ISMC_CLOSED_LOOP_EXTERN(3)
ISMC_CLOSED_LOOP_EXTERN(4)
ISMC_CLOSED_LOOP_EXTERN(5)
ISMC_CLOSED_LOOP_EXTERN(6)
ISMC_CLOSED_LOOP_EXTERN(7)
#undef ISMC_CLOSED_LOOP_EXTERN

}  // namespace ismc
