// Figs. 1-3 of the paper: the ISMC correction w(s) of eq. (3.4) and its change with each parameter, with a
// verdict computed on these numbers for each of the paper's statements about them.
#include <cmath>

#include <fmt/format.h>

#include "ismc/control/ismc.hpp"
#include "reproduce_internal.hpp"

namespace ismc::reproduce {

namespace {

struct WParams {
  double f_b = 0, alpha = 0, beta = 0, gamma = 0, eps = 1;
  double w(double s) const { return ismc_w<double>(s, f_b, alpha, beta, gamma, eps); }
};

constexpr double kSMax = 50.0;   // rad/s
constexpr int kSamples = 4001;   // 0.025 rad/s apart: 20 samples per eps = 0.5 rad/s
// Where the table reads w: near the surface, in between, and far from it (the end of the plotted range).
constexpr double kSNear = 0.25, kSMid = 5.0, kSFar = kSMax;
/// "Near the origin" in the paper's statements: |s| below this (rad/s).
constexpr double kNearOrigin = 1.0;
/// An effect "less observable" or absent: below this fraction of the one it is compared with.
constexpr double kSmall = 0.01;

std::vector<double> s_grid() {
  std::vector<double> s(kSamples);
  for (int i = 0; i < kSamples; ++i) s[static_cast<std::size_t>(i)] = -kSMax + 2.0 * kSMax * i / (kSamples - 1);
  return s;
}

/// The base case: the ISMC gains of joint 1 of the point-to-point example (Table 5 in the paper's), or the
/// law's defaults when that example does not run ISMC.
struct Base {
  WParams p;
  std::string source;  ///< where the numbers come from, for the text
};

Base base_case(const Results& r) {
  const Scenario& sc = r.ptp_file;
  Base b;
  const auto joint1 = [&](const char* name) { return param_values(sc, name).front(); };
  if (sc.controller == ControllerType::ismc) {
    b.p = {joint1("f_b"), joint1("alpha"), joint1("beta"), joint1("gamma"), joint1("eps")};
    const bool table5 = has_paper_gains(sc, PaperGains::table5);
    b.source = fmt::format("the ISMC gains of joint 1 in `{}` ({})", fs::path(sc.source).filename().string(),
                           table5 ? "Table 5 of the paper" : "not those of the paper's Table 5");
  } else {
    const IsmcParams<double, 1> d{};
    b.p = {d.f_b(0), d.alpha(0), d.beta(0), d.gamma(0), d.eps(0)};
    b.source = "the ISMC defaults (the point-to-point example does not run ISMC)";
  }
  return b;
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

std::vector<Family> families() {
  return {
      {"fig01b_alpha", "1b", "{/Symbol a}", "alpha", "rad/s^2", {0, 2, 5, 10, 20}, &WParams::alpha},
      {"fig02a_beta", "2a", "{/Symbol b}", "beta", "rad/s", {1, 5, 10, 20, 50}, &WParams::beta},
      {"fig02b_eps", "2b", "{/Symbol e}", "eps", "rad/s", {0.1, 0.5, 1, 2, 5}, &WParams::eps},
      {"fig03a_fb", "3a", "f_b", "f_b", "rad/s^2", {0, 5, 10, 20, 40}, &WParams::f_b},
      {"fig03b_gamma", "3b", "{/Symbol g}", "gamma", "1/s", {0, 0.01, 0.05, 0.1, 0.2}, &WParams::gamma},
  };
}

/// How a family moves w: the values at the smallest and largest parameter value, near and far from s = 0.
struct Effect {
  double lo = 0, hi = 0;                    ///< the parameter's smallest and largest value
  double near_lo = 0, near_hi = 0;          ///< w(kSNear)
  double far_lo = 0, far_hi = 0;            ///< w(kSFar)
  double near() const { return near_hi - near_lo; }
  double far() const { return far_hi - far_lo; }
};

Effect effect(const WParams& base, const Family& f) {
  Effect e;
  e.lo = f.values.front();
  e.hi = f.values.back();
  WParams a = base, b = base;
  a.*f.member = e.lo;
  b.*f.member = e.hi;
  e.near_lo = a.w(kSNear);
  e.near_hi = b.w(kSNear);
  e.far_lo = a.w(kSFar);
  e.far_hi = b.w(kSFar);
  return e;
}

/// Alpha's behaviour as the paper states it: raising the parameter raises w far from the surface, and
/// near it the change is less than kSmall of that.
bool like_alpha(const Effect& e) { return e.far() > 0 && std::abs(e.near()) < kSmall * std::abs(e.far()); }

/// Whether the tanh term f_b tanh(s/eps) is the largest of the three terms of eq. (3.4) at every sample with
/// 0 < |s| < kNearOrigin, for every value of the family.
bool tanh_dominates_near_origin(const WParams& base, const Family& f, const std::vector<double>& s) {
  for (const double v : f.values) {
    WParams p = base;
    p.*f.member = v;
    for (const double x : s) {
      if (x == 0.0 || std::abs(x) >= kNearOrigin) continue;
      const double th = std::tanh(x / p.eps);
      const double t1 = std::abs(p.f_b * th), t2 = std::abs(p.alpha * std::exp(-p.beta / std::abs(x)) * th),
                   t3 = std::abs(p.gamma * x);
      if (t1 < t2 || t1 < t3) return false;
    }
  }
  return true;
}

std::string values_list(const Family& f) {
  std::string v;
  for (const double x : f.values) v += (v.empty() ? "" : ", ") + fmt::format("{}", x);
  return v;
}

void figure_terms(Context& ctx, const WParams& base, const std::vector<double>& s) {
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
  p.title = "Fig. 1a: w(s) of eq. (3.4) and its terms (base case)";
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

/// One family's figure and its rows of the values table.
void figure_family(Context& ctx, const WParams& base, const std::vector<double>& s, const Family& fam, Table& t) {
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
                      Cell::num(p.w(kSNear), 4), Cell::num(p.w(kSMid), 4), Cell::num(p.w(kSFar), 4)});
  }
  const std::string csv = std::string("data/") + fam.file + ".csv";
  ctx.csv(csv, c.csv());
  Figure f;
  f.png = std::string("figures/") + fam.file + ".png";
  Panel p;
  p.title = fmt::format("Fig. {}: w(s) for several {} (others as the base case)", fam.fig, fam.name);
  p.xlabel = "sliding variable s (rad/s)";
  p.ylabel = "w(s) (rad/s^2)";
  p.key = "top left";
  for (std::size_t k = 0; k < fam.values.size(); ++k)
    p.series.push_back(line(csv, fmt::format("1:{}", k + 2), fmt::format("{} = {} {}", fam.name, fam.values[k], fam.unit),
                            kJointColours[k % 6], 1.8));
  f.panels.push_back(p);
  ctx.figure(f,
             fmt::format("Fig. {} (paper) / ours: w(s) of eq. (3.4) for {} in {{{}}} {}.", fam.fig, fam.plain,
                         values_list(fam), fam.unit),
             csv);
}

/// The paper's statements about Figs. 1-3, each with the numbers behind it and a verdict computed from them.
std::vector<std::string> statements(const WParams& base, const std::vector<Family>& fams, const std::vector<double>& s) {
  const Effect alpha = effect(base, fams[0]), beta = effect(base, fams[1]), eps = effect(base, fams[2]),
               fb = effect(base, fams[3]), gamma = effect(base, fams[4]);
  const bool beta_bounds_kept = std::abs(beta.far()) < kSmall * std::abs(beta.far_hi);
  const bool beta_near_dominated = tanh_dominates_near_origin(base, fams[1], s);
  const bool eps_final_kept = std::abs(eps.far()) < kSmall * std::abs(eps.near());
  const bool fb_like = like_alpha(fb), gamma_like = like_alpha(gamma);
  return {
      fmt::format("\"An increase in alpha results in an increase of the ultimate value of w, but around the origin "
                  "the effect is less observable\": alpha from {} to {} rad/s^2 changes w({}) by {:.3f} rad/s^2 and "
                  "w({}) by {:.2e} rad/s^2 (exp(-beta/|s|) = exp({:g}) there). {}",
                  alpha.lo, alpha.hi, kSFar, alpha.far(), kSNear, alpha.near(), -base.beta / kSNear,
                  verdict(like_alpha(alpha))),
      fmt::format("\"An increase in beta makes w more nonlinear near the origin and does not affect the bounds\": "
                  "every beta has the same limit f_b + alpha + gamma |s| as |s| grows, but at {} rad/s w is {:.3f} "
                  "(beta = {}) vs {:.3f} rad/s^2 (beta = {}): over the plotted range beta {} the level. Near the "
                  "origin (|s| < {} rad/s) the tanh term {} for every beta shown. {}",
                  kSFar, beta.far_lo, beta.lo, beta.far_hi, beta.hi, beta_bounds_kept ? "does not move" : "does move",
                  kNearOrigin, beta_near_dominated ? "is the largest of the three" : "is not always the largest",
                  verdict(beta_bounds_kept && !beta_near_dominated)),
      fmt::format("\"The effects of eps are similar to beta and do not change the final value\": eps from {} to {} "
                  "rad/s changes w({}) from {:.3f} to {:.3f} rad/s^2 and w({}) by {:.2e} rad/s^2 (eps sets the "
                  "slope at the origin, f_b / eps + gamma). {}",
                  eps.lo, eps.hi, kSNear, eps.near_lo, eps.near_hi, kSFar, eps.far(), verdict(eps_final_kept)),
      fmt::format("\"f and gamma behave like alpha\": f_b from {} to {} rad/s^2 changes w({}) by {:.3f} and w({}) "
                  "from {:.3f} to {:.3f} rad/s^2, so near the origin f_b is {} alpha; gamma from {} to {} 1/s adds "
                  "{:.3f} rad/s^2 at {} rad/s and {:.2e} rad/s^2 at {} rad/s, {} alpha. {}",
                  fb.lo, fb.hi, kSFar, fb.far(), kSNear, fb.near_lo, fb.near_hi, fb_like ? "like" : "unlike",
                  gamma.lo, gamma.hi, gamma.far(), kSFar, gamma.near(), kSNear, gamma_like ? "like" : "unlike",
                  verdict(fb_like && gamma_like)),
  };
}

}  // namespace

void section_w(Context& ctx, const Results& r) {
  const Base base = base_case(r);
  const std::vector<double> s = s_grid();
  Document& doc = ctx.doc;
  doc.heading(2, "1. The ISMC correction w(s), eq. (3.4) (the paper's Figs. 1-3)");
  doc.paragraph(fmt::format(
      "w(s) = [f_b + alpha exp(-beta/|s|)] tanh(s/eps) + gamma s, evaluated by `ismc_w()` of "
      "`include/ismc/control/ismc.hpp`, the function the controller uses. The paper does not give the parameters "
      "of its Figs. 1-3; we take {} as the base case (f_b = {} rad/s^2, alpha = {} rad/s^2, beta = {} rad/s, "
      "gamma = {} 1/s, eps = {} rad/s) and vary one parameter at a time over s in [-{}, {}] rad/s.",
      base.source, base.p.f_b, base.p.alpha, base.p.beta, base.p.gamma, base.p.eps, kSMax, kSMax));

  figure_terms(ctx, base.p, s);
  const std::vector<Family> fams = families();
  Table t;
  t.header = {"figure",
              "parameter",
              "value",
              fmt::format("w({} rad/s) (rad/s^2)", kSNear),
              fmt::format("w({} rad/s) (rad/s^2)", kSMid),
              fmt::format("w({} rad/s) (rad/s^2)", kSFar)};
  for (const Family& fam : fams) figure_family(ctx, base.p, s, fam, t);
  ctx.table(fmt::format("w(s) near the surface ({} rad/s), at {} rad/s and far from it ({} rad/s) for each "
                        "parameter value",
                        kSNear, kSMid, kSFar),
            t, "data/table_w_values.csv");

  doc.paragraph("What the paper says of these figures, against the numbers in the table:");
  doc.bullets(statements(base.p, fams, s));
}

}  // namespace ismc::reproduce
