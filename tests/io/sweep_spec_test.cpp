// Sweep specs (io/sweep_spec.hpp, docs/sweeps.md): the run order of grids, the draws of each distribution
// (moments against their closed forms), their independence from the order of axes and of runs, and the
// refusals of a bad spec naming the line and the field.
#include "ismc/io/sweep_spec.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ismc/core/errors.hpp"

namespace ismc {
namespace {

SweepSpec parse(const std::string& text) { return parse_sweep_spec(text, "spec.yaml", "/base"); }

std::string refusal(const std::string& text) {
  try {
    (void)parse(text);
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::bad_file);
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << text;
  return {};
}

TEST(SweepSpec, GridIsTheProductWithTheLastAxisFastestAndRunsRepeatEachPoint) {
  const SweepSpec s = parse("scenario: s.yaml\nruns: 2\ngrid: {a.x: [1, 2, 3], b.y: [[1, 2], [3, 4]]}\n");
  EXPECT_EQ(s.scenario_path, "/base/s.yaml");
  ASSERT_EQ(s.run_count(), 12u);
  EXPECT_EQ(s.keys(), (std::vector<std::string>{"a.x", "b.y"}));
  // run r: point r / 2; point p: a = p / 2, b = p % 2.
  EXPECT_EQ(s.values(0, 2), (std::vector<std::string>{"1", "[1, 2]"}));
  EXPECT_EQ(s.values(1, 2), (std::vector<std::string>{"1", "[1, 2]"}));
  EXPECT_EQ(s.values(2, 2), (std::vector<std::string>{"1", "[3, 4]"}));
  EXPECT_EQ(s.values(4, 2), (std::vector<std::string>{"2", "[1, 2]"}));
  EXPECT_EQ(s.values(11, 2), (std::vector<std::string>{"3", "[3, 4]"}));
  EXPECT_EQ(s.overrides(11, 2), (std::vector<std::string>{"a.x=3", "b.y=[3, 4]"}));
}

TEST(SweepSpec, LinspaceAndLogspaceHitTheirEndsExactly) {
  const SweepSpec s = parse("scenario: /abs/s.yaml\ngrid: {k: {linspace: [0.1, 0.3, 3]}, m: {logspace: [1, 100, 3]}}\n");
  EXPECT_EQ(s.scenario_path, "/abs/s.yaml");
  ASSERT_EQ(s.grid[0].values.size(), 3u);
  EXPECT_EQ(s.grid[0].values[0], "0.1");
  EXPECT_EQ(s.grid[0].values[2], "0.3");
  EXPECT_DOUBLE_EQ(std::stod(s.grid[0].values[1]), 0.1 + 0.5 * (0.3 - 0.1));
  EXPECT_EQ(s.grid[1].values[0], "1");
  EXPECT_NEAR(std::stod(s.grid[1].values[1]), 10.0, 1e-12);
  EXPECT_EQ(s.grid[1].values[2], "100");
}

std::string fmt_spec(int n) {
  return "scenario: s\nseed: 11\nruns: " + std::to_string(n) +
         "\nrandom: {u: {uniform: [0, 2]}, g: {normal: [10, 2]}, l: {lognormal: [0.1, 0.3]}, "
         "w: {log_uniform: [1, 100]}}\n";
}

// Moments of n draws against the distribution's mean and variance, within 5 standard errors.
void expect_moments(const SweepSpec& s, std::size_t axis, double mean, double var, int n) {
  double m = 0.0, m2 = 0.0;
  for (int r = 0; r < n; ++r) {
    const double x = s.draw(static_cast<std::size_t>(r), axis, 0);
    m += x;
    m2 += x * x;
  }
  m /= n;
  const double v = m2 / n - m * m;
  EXPECT_NEAR(m, mean, 5.0 * std::sqrt(var / n)) << s.random[axis].key;
  EXPECT_NEAR(v, var, 0.05 * var) << s.random[axis].key;
}

TEST(SweepSpec, DrawsHaveTheMomentsOfTheirDistributions) {
  const int n = 40000;
  const SweepSpec s = parse(fmt_spec(n));
  expect_moments(s, 0, 1.0, 4.0 / 12.0, n);                        // uniform [0, 2]
  expect_moments(s, 1, 10.0, 4.0, n);                              // normal (10, 2)
  const double mu = 0.1, sg = 0.3;                                  // lognormal
  expect_moments(s, 2, std::exp(mu + sg * sg / 2), (std::exp(sg * sg) - 1) * std::exp(2 * mu + sg * sg), n);
  const double a = 1.0, b = 100.0;                                  // log-uniform: mean (b - a) / ln(b / a)
  const double L = std::log(b / a), lmean = (b - a) / L, l2 = (b * b - a * a) / (2 * L);
  expect_moments(s, 3, lmean, l2 - lmean * lmean, n);
  for (int r = 0; r < n; ++r) {
    const double u = s.draw(static_cast<std::size_t>(r), 0, 0);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 2.0);
  }
}

TEST(SweepSpec, ADrawDependsOnSeedRunKeyAndJointOnlyNotOnTheOrderOfAxes) {
  const SweepSpec a = parse("scenario: s\nseed: 3\nruns: 5\nrandom: {p: {uniform: [0, 1]}, q: {normal: [0, 1], per_joint: true}}\n");
  const SweepSpec b = parse("scenario: s\nseed: 3\nruns: 5\nrandom: {z: {uniform: [0, 1]}, q: {normal: [0, 1], per_joint: true}, p: {uniform: [0, 1]}}\n");
  const SweepSpec c = parse("scenario: s\nseed: 4\nruns: 5\nrandom: {p: {uniform: [0, 1]}}\n");
  for (std::size_t r = 0; r < 5; ++r) {
    EXPECT_EQ(a.draw(r, 0, 0), b.draw(r, 2, 0));
    for (int j = 1; j <= 3; ++j) EXPECT_EQ(a.draw(r, 1, j), b.draw(r, 1, j));
    EXPECT_NE(a.draw(r, 0, 0), c.draw(r, 0, 0));
    EXPECT_NE(a.draw(r, 1, 1), a.draw(r, 1, 2));
  }
  EXPECT_NE(a.draw(0, 0, 0), a.draw(1, 0, 0));
  // A per-joint value is a YAML list of dof numbers that read back exactly.
  const std::vector<std::string> v = a.values(2, 3);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(std::stod(v[0]), a.draw(2, 0, 0));
  EXPECT_EQ(v[1].front(), '[');
  EXPECT_EQ(std::stod(v[1].substr(1)), a.draw(2, 1, 1));
}

TEST(SweepSpec, RefusesWhatCannotRunNamingTheLineAndField) {
  EXPECT_NE(refusal("runs: 3\n").find("scenario"), std::string::npos);
  EXPECT_NE(refusal("scenario: s\nrandom: {p: {uniform: [0, 1]}}\n").find("runs"), std::string::npos);
  EXPECT_NE(refusal("scenario: s\nruns: 0\n").find("spec.yaml:2: runs"), std::string::npos);
  EXPECT_NE(refusal("scenario: s\nruns: 2\nrandom:\n  p: {uniform: [2, 1]}\n").find("spec.yaml:4: random.p.uniform[1]"),
            std::string::npos);
  EXPECT_NE(refusal("scenario: s\nruns: 2\nrandom: {p: {gauss: [0, 1]}}\n").find("gauss"), std::string::npos);
  EXPECT_NE(refusal("scenario: s\nruns: 2\nrandom: {p: {normal: [0, -1]}}\n").find("standard deviation"),
            std::string::npos);
  EXPECT_NE(refusal("scenario: s\ngrid: {p: [1]}\nrandom: {p: {uniform: [0, 1]}}\nruns: 2\n").find("second axis"),
            std::string::npos);
  EXPECT_NE(refusal("scenario: s\ngrid: {'a b': [1]}\n").find("dotted scenario key"), std::string::npos);
  EXPECT_NE(refusal("scenario: s\ngrid: {p: {logspace: [0, 1, 3]}}\n").find("> 0"), std::string::npos);
  EXPECT_NE(refusal("scenario: s\nset: [novalue]\n").find("key=value"), std::string::npos);
  EXPECT_NE(refusal("scenario: s\nsed: 1\n").find("sed"), std::string::npos);
}

// Found by tests/fuzz (regressions/sweep_spec): a fixed override whose value is not YAML was taken, and every
// run of the sweep then failed on it. Refused at the spec's line, as an empty value is.
TEST(SweepSpec, RefusesAFixedOverrideWhoseValueIsNotYamlAtItsLine) {
  const std::string bad = refusal("scenario: s\nset:\n  - sim.duration=2\n  - sim.duration=`.5\n");
  EXPECT_NE(bad.find("spec.yaml:4: set[1]: expected an override key=value whose value is YAML"), std::string::npos)
      << bad;
  const std::string empty = refusal("scenario: s\nset: [sim.duration=]\n");
  EXPECT_NE(empty.find("spec.yaml:2: set[0]: expected an override key=value with a value"), std::string::npos)
      << empty;
  EXPECT_EQ(parse("scenario: s\nset: [sim.duration=2, plant.payload.mass=~]\n").fixed.size(), 2u);
}

// Found by tests/fuzz (regressions/sweep_spec/grid-value-empty-tag.yaml): a grid value that is an empty scalar
// (a bare tag `!`, or '') made the override "controller.lambda=", refused by every run. Refused at its line.
TEST(SweepSpec, RefusesAnEmptyGridValueAtItsLine) {
  const std::string tag = refusal("scenario: s\ngrid:\n  controller.lambda: [0, !, 4]\n");
  EXPECT_EQ(tag.rfind("spec.yaml:3: ", 0), 0u) << tag;
  EXPECT_NE(tag.find("controller.lambda[1]: expected a value (a number, a word or a list)"), std::string::npos) << tag;
  EXPECT_NE(refusal("scenario: s\ngrid:\n  controller.lambda: [1, '']\n").find("spec.yaml:3:"), std::string::npos);
  const SweepSpec ok = parse("scenario: s\ngrid:\n  controller.lambda: [0, 2, 4]\n");
  EXPECT_EQ(ok.overrides(1, 2), std::vector<std::string>{"controller.lambda=2"});
}

// Found by the sweep_spec fuzz target (tests/fuzz/regressions/sweep_spec/nul-before-n-in-grid-value.yaml): a NUL
// byte in a grid value, which yaml-cpp 0.7 read as the start of an escape ("8<NUL>N" became the bytes 0x38 0x85),
// so the spec made an override ("cda=8\x85") that is not UTF-8. Now refused at the byte's line and column.
TEST(SweepSpec, RefusesTheNulByteTheFuzzerFoundAtItsLine) {
  const std::string text("scenario: ../exam/l_pt pal)\ngrid:   \n  cda: [8\0N, 04]     #@       #@  WWWW4)\n", 78);
  const std::string nul = refusal(text);
  EXPECT_EQ(nul.rfind("spec.yaml:3: document: expected text, found the control character 0x00 at column 10", 0), 0u) << nul;
  // Written as an escape, the same value is read and made into an override that is UTF-8.
  const SweepSpec ok = parse("scenario: s\ngrid:\n  cda: [\"8\\x85\", 4]\n");
  EXPECT_EQ(ok.overrides(0, 1).size(), 1u);
  EXPECT_NE(refusal("scenario: s\ngrid:\n  cda: [\"8\\N\", 4]\n").find("spec.yaml:3: document"), std::string::npos);
}

}  // namespace
}  // namespace ismc
