#pragma once
/// @file
/// The per-sample record of a run in memory, as a structure of arrays: one contiguous column of doubles per
/// quantity, in the order and with the names of trajectory.csv's columns (docs/scenario-format.md):
///     t, q1..qn, qd1..qdn, qdes1..qdesn, qddes1..qddesn, ucmd1..ucmdn, u1..un, corr1..corrn, s1..sn,
///     ee_x, ee_y, ee_z, ee_x_des, ee_y_des, ee_z_des
/// (qddes is the reference's joint speed, qd of the reference). Storage for every sample of the run is
/// reserved before the loop starts (TraceRecorder): recording a sample allocates nothing.

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ismc/sim/closed_loop.hpp"

namespace ismc {

class Trace {
 public:
  /// Empties the trace and makes room for `capacity` samples of a run with dof joints.
  void reset(int dof, std::size_t capacity);

  int dof() const noexcept { return dof_; }
  std::size_t rows() const noexcept { return rows_; }
  std::size_t columns() const noexcept { return static_cast<std::size_t>(8 * dof_ + 7); }
  /// Column c (0 <= c < columns()), rows() values.
  std::span<const double> column(std::size_t c) const noexcept { return {data_.data() + c * capacity_, rows_}; }
  /// The column of that name (the trajectory.csv header); throws std::out_of_range for an unknown name.
  std::span<const double> column(std::string_view name) const;
  /// The names of the columns for n joints, in order (the header of trajectory.csv).
  static std::vector<std::string> column_names(int n);

  /// Appends one sample (dof() == N, rows() < the reserved capacity: otherwise nothing is written).
  template <int N> void append(const SampleRecord<N>& r) noexcept {
    if (N != dof_ || rows_ >= capacity_) return;
    double* base = data_.data() + rows_;
    std::size_t c = 0;
    const auto put = [&](double v) { base[(c++) * capacity_] = v; };
    const auto vec = [&](const auto& v) {
      for (int i = 0; i < v.size(); ++i) put(v(i));
    };
    const StageOutput<N>& o = *r.stage;
    put(r.t);
    vec(r.q);
    vec(r.qd);
    vec(r.q_des);
    vec(r.qd_des);
    vec(o.u_cmd);
    vec(o.u);
    vec(o.corr);
    vec(o.s);
    vec(r.ee);
    vec(r.ee_des);
    ++rows_;
  }

 private:
  int dof_ = 0;
  std::size_t rows_ = 0, capacity_ = 0;
  std::vector<double> data_;  ///< column-major: column c, sample k at data_[c * capacity_ + k]
};

/// The observer that records every sample of a run into a Trace.
template <int N> class TraceRecorder final : public SampleObserver<N> {
 public:
  explicit TraceRecorder(Trace& t) : trace_(t) {}
  void on_sample(const SampleRecord<N>& r) noexcept override { trace_.append<N>(r); }

 private:
  Trace& trace_;
};

}  // namespace ismc
