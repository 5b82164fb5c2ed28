// The in-memory trace of a run (run/trace.hpp).
#include "ismc/run/trace.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace ismc {

void Trace::reset(int dof, std::size_t capacity) {
  dof_ = dof;
  rows_ = 0;
  capacity_ = capacity;
  data_.assign(columns() * capacity, 0.0);
}

std::vector<std::string> Trace::column_names(int n) {
  std::vector<std::string> c;
  c.reserve(static_cast<std::size_t>(8 * n + 7));
  c.emplace_back("t");
  for (const char* prefix : {"q", "qd", "qdes", "qddes", "ucmd", "u", "corr", "s"})
    for (int i = 1; i <= n; ++i) c.push_back(fmt::format("{}{}", prefix, i));
  for (const char* e : {"ee_x", "ee_y", "ee_z", "ee_x_des", "ee_y_des", "ee_z_des"}) c.emplace_back(e);
  return c;
}

std::span<const double> Trace::column(std::string_view name) const {
  const std::vector<std::string> names = column_names(dof_);
  for (std::size_t c = 0; c < names.size(); ++c)
    if (names[c] == name) return column(c);
  throw std::out_of_range(fmt::format("trace: no column '{}'", name));
}

}  // namespace ismc
