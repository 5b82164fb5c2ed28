#pragma once
/// @file
/// What a run's outputs need in memory, for the bounded-work check of the scenario reader (docs/scenario-format.md,
/// docs/reliability.md "Bounded work"). Host-side.

#include <unistd.h>

namespace ismc {

/// Bytes of memory a run of `samples` samples with dof joints takes to record its trace and write it to
/// trajectory.csv (io/trajectory_csv.hpp): the trace, 8 bytes a value, and the later half of the rows formatted
/// while the first is written, at most 25 characters a value: (8 n + 7) (8 + 12.5) bytes a sample.
inline double trajectory_memory_bytes(int dof, long samples) {
  const double columns = 8.0 * dof + 7.0;
  return static_cast<double>(samples) * columns * (8.0 + 12.5);
}

/// Bytes of the reference table of a run (trajectory/joint_table.hpp: t, q_d, qd_d, qdd_d, p_desired,
/// p_reference): (3 n + 7) doubles a sample.
inline double reference_table_bytes(int dof, long samples) {
  return static_cast<double>(samples) * (3.0 * dof + 7.0) * 8.0;
}

/// This machine's physical memory in bytes (0 if unknown).
inline double physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

}  // namespace ismc
