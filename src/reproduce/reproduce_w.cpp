// Figs. 1-3 of the paper: the ISMC correction w(s) of eq. (3.4) and its change with each parameter.
#include <cmath>

#include <fmt/format.h>

#include "ismc/control/ismc.hpp"
#include "reproduce_internal.hpp"

namespace ismc::reproduce {

namespace {

struct WParams {
  double f_b = 10, alpha = 2, beta = 10, gamma = 0.01, eps = 0.5;  // Table 5, joint 1
  double w(double s) const { return ismc_w<double>(s, f_b, alpha, beta, gamma, eps); }
};

constexpr double kSMax = 50.0;   // rad/s
constexpr int kSamples = 4001;   // 0.025 rad/s apart: 20 samples per eps = 0.5 rad/s

std::vector<double> s_grid() {
  std::vector<double> s(kSamples);
  for (int i = 0; i < kSamples; ++i) s[static_cast<std::size_t>(i)] = -kSMax + 2.0 * kSMax * i / (kSamples - 1);
  return s;
}

struct Family {
  const char* file;     // figure and data name
  const char* fig;      // the paper's figure
  const char* name;     // parameter name in the legend (gnuplot enhanced text)
  const char* plain;    // in the tables
  const char* unit;
  std::vector<double> values;
  double WParams::*member;
};

std::string verdict(bool agrees) { return agrees ? "Agrees." : "Does not agree."; }

}  // namespace

void section_w(Context& ctx) {
  const WParams base;
  const std::vector<double> s = s_grid();
  Document& doc = ctx.doc;
  doc.heading(2, "1. The ISMC correction w(s), eq. (3.4) (the paper's Figs. 1-3)");
  doc.paragraph(fmt::format(
      "w(s) = [f_b + alpha exp(-beta/|s|)] tanh(s/eps) + gamma s, evaluated by `ismc_w()` of "
      "`include/ismc/control/ismc.hpp`, the function the controller uses. The paper does not give the parameters "
      "of its Figs. 1-3; we take the Table 5 gains of joint 1 as the base case (f_b = {} rad/s^2, alpha = {} "
      "rad/s^2, beta = {} rad/s, gamma = {} 1/s, eps = {} rad/s) and vary one parameter at a time over s in "
      "[-{}, {}] rad/s.",
      base.f_b, base.alpha, base.beta, base.gamma, base.eps, kSMax, kSMax));

  // Fig. 1a: w(s) and its three terms.
  {
    Columns c;
    c.add("s", s);
    std::vector<double> w, t1, t2, t3;
    for (const double x : s) {
      w.push_back(base.w(x));
      const double th = std::tanh(x / base.eps);
      t1.push_back(base.f_b * th);
      t2.push_back(x == 0.0 ? 0.0 : base.alpha * std::exp(-base.beta / std::abs(x)) * th);
      t3.push_back(base.gamma * x);
    }
    c.add("w", w);
    c.add("fb_tanh", t1);
    c.add("alpha_exp_tanh", t2);
    c.add("gamma_s", t3);
    const std::string csv = "data/fig01a_w.csv";
    ctx.csv(csv, c.csv());
    Figure f;
    f.png = "figures/fig01a_w.png";
    Panel p;
    p.title = "Fig. 1a: w(s) of eq. (3.4) and its terms (Table 5, joint 1)";
    p.xlabel = "sliding variable s (rad/s)";
    p.ylabel = "w(s) (rad/s^2)";
    p.key = "top left";
    p.series.push_back(line(csv, "1:2", "w(s)", kIsmcColour, 2.4));
    p.series.push_back(line(csv, "1:3", "f_b tanh(s/{/Symbol e})", kJointColours[1], 1.4, 2));
    p.series.push_back(line(csv, "1:4", "{/Symbol a} exp(-{/Symbol b}/|s|) tanh(s/{/Symbol e})", kJointColours[2], 1.4, 4));
    p.series.push_back(line(csv, "1:5", "{/Symbol g} s", kJointColours[4], 1.4, 3));
    f.panels.push_back(p);
    ctx.figure(f, "Fig. 1a (paper) / ours: w(s) against s with the base parameters, and the three terms of eq. (3.4).",
               csv);
  }

  std::vector<Family> fams = {
      {"fig01b_alpha", "1b", "{/Symbol a}", "alpha", "rad/s^2", {0, 2, 5, 10, 20}, &WParams::alpha},
      {"fig02a_beta", "2a", "{/Symbol b}", "beta", "rad/s", {1, 5, 10, 20, 50}, &WParams::beta},
      {"fig02b_eps", "2b", "{/Symbol e}", "eps", "rad/s", {0.1, 0.5, 1, 2, 5}, &WParams::eps},
      {"fig03a_fb", "3a", "f_b", "f_b", "rad/s^2", {0, 5, 10, 20, 40}, &WParams::f_b},
      {"fig03b_gamma", "3b", "{/Symbol g}", "gamma", "1/s", {0, 0.01, 0.05, 0.1, 0.2}, &WParams::gamma},
  };
  Table t;
  t.header = {"figure", "parameter", "value", "w(0.25 rad/s) (rad/s^2)", "w(5 rad/s) (rad/s^2)",
              "w(50 rad/s) (rad/s^2)"};
  for (const Family& fam : fams) {
    Columns c;
    c.add("s", s);
    for (const double v : fam.values) {
      WParams p = base;
      p.*fam.member = v;
      std::vector<double> w;
      w.reserve(s.size());
      for (const double x : s) w.push_back(p.w(x));
      c.add(fmt::format("w_{}_{}", fam.plain, v), std::move(w));
      t.rows.push_back({Cell::str(std::string("Fig. ") + fam.fig), Cell::str(fam.plain), Cell::num(v, 2),
                        Cell::num(p.w(0.25), 4), Cell::num(p.w(5.0), 4), Cell::num(p.w(50.0), 4)});
    }
    const std::string csv = std::string("data/") + fam.file + ".csv";
    ctx.csv(csv, c.csv());
    Figure f;
    f.png = std::string("figures/") + fam.file + ".png";
    Panel p;
    p.title = fmt::format("Fig. {}: w(s) for several {} (others as Table 5, joint 1)", fam.fig, fam.name);
    p.xlabel = "sliding variable s (rad/s)";
    p.ylabel = "w(s) (rad/s^2)";
    p.key = "top left";
    for (std::size_t k = 0; k < fam.values.size(); ++k)
      p.series.push_back(line(csv, fmt::format("1:{}", k + 2), fmt::format("{} = {} {}", fam.name, fam.values[k], fam.unit),
                              kJointColours[k % 6], 1.8));
    f.panels.push_back(p);
    ctx.figure(f,
               fmt::format("Fig. {} (paper) / ours: w(s) of eq. (3.4) for {} in {{{}}} {}.", fam.fig, fam.plain,
                           [&] {
                             std::string v;
                             for (const double x : fam.values) v += (v.empty() ? "" : ", ") + fmt::format("{}", x);
                             return v;
                           }(),
                           fam.unit),
               csv);
  }
  ctx.table("w(s) near the surface (0.25 rad/s), at 5 rad/s and far from it (50 rad/s) for each parameter value",
            t, "data/table_w_values.csv");

  // The paper's statements about Figs. 1-3, checked on the numbers above.
  const auto w_at = [&](double WParams::*m, double v, double x) {
    WParams p = base;
    p.*m = v;
    return p.w(x);
  };
  doc.paragraph("What the paper says of these figures, against the numbers in the table:");
  doc.bullets({
      fmt::format("\"An increase in alpha results in an increase of the ultimate value of w, but around the origin "
                  "the effect is less observable\": alpha from 0 to 20 rad/s^2 changes w(50) by {:.3f} rad/s^2 and "
                  "w(0.25) by {:.2e} rad/s^2 (exp(-beta/|s|) = exp(-40) there). {}",
                  w_at(&WParams::alpha, 20, 50) - w_at(&WParams::alpha, 0, 50),
                  w_at(&WParams::alpha, 20, 0.25) - w_at(&WParams::alpha, 0, 0.25),
                  verdict(std::abs(w_at(&WParams::alpha, 20, 0.25) - w_at(&WParams::alpha, 0, 0.25)) <
                          0.01 * std::abs(w_at(&WParams::alpha, 20, 50) - w_at(&WParams::alpha, 0, 50)))),
      fmt::format("\"An increase in beta makes w more nonlinear near the origin and does not affect the bounds\": "
                  "every beta has the same limit f_b + alpha + gamma |s| as |s| grows, but at 50 rad/s w is still "
                  "{:.3f} (beta = 1) vs {:.3f} rad/s^2 (beta = 50): over the plotted range beta does move the level. "
                  "Near the origin (|s| < 1 rad/s) the tanh term dominates for every beta shown.",
                  w_at(&WParams::beta, 1, 50), w_at(&WParams::beta, 50, 50)),
      fmt::format("\"The effects of eps are similar to beta and do not change the final value\": eps from 0.1 to 5 "
                  "rad/s changes w(0.25) from {:.3f} to {:.3f} rad/s^2 and w(50) by {:.2e} rad/s^2 (eps sets the "
                  "slope at the origin, f_b / eps + gamma). {}",
                  w_at(&WParams::eps, 0.1, 0.25), w_at(&WParams::eps, 5, 0.25),
                  w_at(&WParams::eps, 5, 50) - w_at(&WParams::eps, 0.1, 50),
                  verdict(std::abs(w_at(&WParams::eps, 5, 50) - w_at(&WParams::eps, 0.1, 50)) <
                          0.01 * std::abs(w_at(&WParams::eps, 5, 0.25) - w_at(&WParams::eps, 0.1, 0.25)))),
      fmt::format("\"f and gamma behave like alpha\": f_b moves the whole level, near the origin too (w(0.25) from "
                  "{:.3f} to {:.3f} rad/s^2 for f_b = 0 to 40), so f_b is unlike alpha there; gamma adds gamma s, "
                  "{:.3f} rad/s^2 at 50 rad/s for gamma = 0.2 1/s, and almost nothing near the origin, like alpha.",
                  w_at(&WParams::f_b, 0, 0.25), w_at(&WParams::f_b, 40, 0.25),
                  w_at(&WParams::gamma, 0.2, 50) - w_at(&WParams::gamma, 0, 50)),
  });
}

}  // namespace ismc::reproduce
