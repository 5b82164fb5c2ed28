// The trace of a run (run/trace.hpp): the columns of trajectory.csv in file order, values where the recorder
// put them, nothing written beyond the reserved storage, unknown names refused.
#include "ismc/run/trace.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

namespace ismc {
namespace {

TEST(Trace, ColumnNamesAreThoseOfTrajectoryCsv) {
  const std::vector<std::string> c = Trace::column_names(2);
  const std::vector<std::string> expect = {"t",     "q1",    "q2",    "qd1",   "qd2",      "qdes1",    "qdes2",
                                           "qddes1", "qddes2", "ucmd1", "ucmd2", "u1",      "u2",       "corr1",
                                           "corr2", "s1",    "s2",    "ee_x",  "ee_y",     "ee_z",     "ee_x_des",
                                           "ee_y_des", "ee_z_des"};
  EXPECT_EQ(c, expect);
}

TEST(Trace, TheRecorderFillsEachColumnAndStopsAtTheReservedRows) {
  Trace tr;
  tr.reset(2, 2);
  TraceRecorder<2> rec(tr);
  StageOutput<2> o;
  SampleRecord<2> r;
  r.stage = &o;
  for (int k = 0; k < 3; ++k) {
    r.t = k;
    r.q << 10 + k, 20 + k;
    r.qd_des << 30 + k, 40 + k;
    o.u_cmd << 50 + k, 60 + k;
    r.ee_des << 1, 2, 3 + k;
    rec.on_sample(r);
  }
  ASSERT_EQ(tr.rows(), 2u);  // the third sample had no room
  EXPECT_EQ(tr.column("t")[1], 1.0);
  EXPECT_EQ(tr.column("q2")[1], 21.0);
  EXPECT_EQ(tr.column("qddes1")[0], 30.0);  // qddes is the reference speed
  EXPECT_EQ(tr.column("ucmd2")[1], 61.0);
  EXPECT_EQ(tr.column("ee_z_des")[1], 4.0);
  EXPECT_THROW((void)tr.column("nope"), std::out_of_range);
}

}  // namespace
}  // namespace ismc
