// Sweep specifications (io/sweep_spec.hpp, docs/sweeps.md): reading and checking the spec, and the values of
// each run, grid points and counter-based random draws.
#include "ismc/io/sweep_spec.hpp"

#include <cctype>
#include <cmath>
#include <limits>
#include <filesystem>
#include <numbers>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "ismc/core/errors.hpp"
#include "ismc/io/yaml_util.hpp"

namespace ismc {

const char* to_string(SweepDistribution d) noexcept {
  switch (d) {
    case SweepDistribution::uniform: return "uniform";
    case SweepDistribution::normal: return "normal";
    case SweepDistribution::lognormal: return "lognormal";
    case SweepDistribution::log_uniform: return "log_uniform";
  }
  return "unknown";
}

namespace {

constexpr std::size_t kMaxRuns = 10'000'000;

std::uint64_t splitmix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// FNV-1a of a key: the key's stream, so that a draw does not depend on the order of the axes.
std::uint64_t key_hash(const std::string& key) noexcept {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (const char c : key) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ull;
  }
  return h;
}

/// A YAML value as one line of flow YAML (a scalar as written, a list as [a, b]).
std::string flow_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

/// A key must look like a `--set` key: dotted names.
void check_key(const yaml::Field& f, const std::string& key) {
  bool ok = !key.empty() && key.front() != '.' && key.back() != '.' && key.find("..") == std::string::npos;
  for (const char c : key) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.');
  if (!ok) f.fail("a dotted scenario key such as controller.lambda", fmt::format("'{}'", key));
}

SweepGridAxis grid_axis(const std::string& key, const yaml::Field& f) {
  SweepGridAxis axis{key, {}};
  if (f.is_list()) {
    for (const yaml::Field& e : f.elements(1, kMaxRuns, "values")) {
      // A map, and an empty scalar (`!` or `''`: its override KEY= would be refused by every run).
      if (e.is_map() || (e.is_scalar() && e.node().Scalar().empty())) e.fail("a value (a number, a word or a list)");
      axis.values.push_back(flow_text(e.node()));
    }
    return axis;
  }
  if (!f.is_map()) f.fail("a list of values or {linspace: [a, b, n]} or {logspace: [a, b, n]}");
  f.expect_keys({"linspace", "logspace"}, "a list of values or {linspace: [a, b, n]} or {logspace: [a, b, n]}");
  const bool log = f.get("logspace").has_value();
  const std::optional<yaml::Field> spec = f.one_of({"linspace", "logspace"}, true);
  const std::vector<yaml::Field> e = spec->elements(3, "numbers a, b, n");
  const double a = e[0].number(), b = e[1].number();
  const long long n = e[2].integer();
  if (n < 1 || static_cast<std::size_t>(n) > kMaxRuns) e[2].fail(fmt::format("a count of 1 to {}", kMaxRuns));
  if (log && !(a > 0.0)) e[0].fail("a start > 0 (logspace)");
  if (log && !(b > 0.0)) e[1].fail("an end > 0 (logspace)");
  for (long long i = 0; i < n; ++i) {
    const double t = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
    double v = log ? std::exp(std::log(a) + t * (std::log(b) - std::log(a))) : a + t * (b - a);
    if (i == n - 1) v = b;  // the end exactly as written
    if (i == 0) v = a;
    axis.values.push_back(yaml::format_number(v));
  }
  return axis;
}

SweepRandomAxis random_axis(const std::string& key, const yaml::Field& f) {
  constexpr const char* what = "a distribution {uniform: [a, b]}, {normal: [mu, sigma]}, {lognormal: [mu, sigma]} "
                               "or {log_uniform: [a, b]}, with per_joint: true|false";
  if (!f.is_map()) f.fail(what);
  f.expect_keys({"uniform", "normal", "lognormal", "log_uniform", "per_joint"}, what);
  SweepRandomAxis axis;
  axis.key = key;
  const std::optional<yaml::Field> d = f.one_of({"uniform", "normal", "lognormal", "log_uniform"}, true);
  const std::vector<yaml::Field> p = d->elements(2, "numbers");
  axis.a = p[0].number();
  axis.b = p[1].number();
  const std::string name = d->path().substr(d->path().rfind('.') + 1);
  if (name == "uniform") {
    axis.distribution = SweepDistribution::uniform;
    if (!(axis.b >= axis.a)) p[1].fail(fmt::format("an upper end >= the lower end {}", axis.a));
  } else if (name == "normal" || name == "lognormal") {
    axis.distribution = name == "normal" ? SweepDistribution::normal : SweepDistribution::lognormal;
    if (!(axis.b >= 0.0)) p[1].fail("a standard deviation >= 0");
  } else {
    axis.distribution = SweepDistribution::log_uniform;
    if (!(axis.a > 0.0)) p[0].fail("a lower end > 0 (log_uniform)");
    if (!(axis.b >= axis.a)) p[1].fail(fmt::format("an upper end >= the lower end {}", axis.a));
  }
  if (const auto pj = f.get("per_joint")) axis.per_joint = pj->boolean();
  return axis;
}

}  // namespace

double sweep_uniform(std::uint64_t seed, std::size_t run, const std::string& key, int joint, int stream) noexcept {
  std::uint64_t x = splitmix64(seed ^ 0x5EEDull);
  x = splitmix64(x ^ key_hash(key));
  x = splitmix64(x ^ static_cast<std::uint64_t>(run));
  x = splitmix64(x ^ (static_cast<std::uint64_t>(joint) << 8 | static_cast<std::uint64_t>(stream)));
  return static_cast<double>(x >> 11) * 0x1.0p-53;
}

// Saturating: a product of axes that overflows size_t counts as SIZE_MAX (refused by the run limit), never as
// the small number it would wrap to.
std::size_t SweepSpec::grid_points() const noexcept {
  std::size_t n = 1;
  for (const SweepGridAxis& a : grid) {
    const std::size_t k = a.values.size();
    n = k != 0 && n > std::numeric_limits<std::size_t>::max() / k ? std::numeric_limits<std::size_t>::max() : n * k;
  }
  return n;
}

std::size_t SweepSpec::run_count() const noexcept {
  const std::size_t g = grid_points(), d = static_cast<std::size_t>(draws);
  return d != 0 && g > std::numeric_limits<std::size_t>::max() / d ? std::numeric_limits<std::size_t>::max() : g * d;
}

std::vector<std::string> SweepSpec::keys() const {
  std::vector<std::string> k;
  for (const SweepGridAxis& a : grid) k.push_back(a.key);
  for (const SweepRandomAxis& a : random) k.push_back(a.key);
  return k;
}

double SweepSpec::draw(std::size_t run, std::size_t axis, int joint) const noexcept {
  const SweepRandomAxis& ax = random[axis];
  const double u = sweep_uniform(seed, run, ax.key, joint, 0);
  const auto gauss = [&] {
    // Box-Muller with 1 - u in (0, 1] so that the logarithm is finite.
    const double v = sweep_uniform(seed, run, ax.key, joint, 1);
    return std::sqrt(-2.0 * std::log(1.0 - u)) * std::cos(2.0 * std::numbers::pi * v);
  };
  switch (ax.distribution) {
    case SweepDistribution::uniform: return ax.a + (ax.b - ax.a) * u;
    case SweepDistribution::normal: return ax.a + ax.b * gauss();
    case SweepDistribution::lognormal: return std::exp(ax.a + ax.b * gauss());
    case SweepDistribution::log_uniform:
      return std::exp(std::log(ax.a) + (std::log(ax.b) - std::log(ax.a)) * u);
  }
  return 0.0;
}

std::vector<std::string> SweepSpec::values(std::size_t run, int dof) const {
  std::size_t point = run / static_cast<std::size_t>(draws);
  std::vector<std::string> v(grid.size());  // the grid point's values, the last axis fastest
  for (std::size_t i = grid.size(); i-- > 0;) {
    const std::size_t n = grid[i].values.size();
    v[i] = grid[i].values[point % n];
    point /= n;
  }
  for (std::size_t a = 0; a < random.size(); ++a) {
    if (!random[a].per_joint) {
      v.push_back(yaml::format_number(draw(run, a, 0)));
      continue;
    }
    std::string list = "[";
    for (int j = 0; j < dof; ++j) list += (j > 0 ? ", " : "") + yaml::format_number(draw(run, a, j + 1));
    v.push_back(list + "]");
  }
  return v;
}

std::vector<std::string> SweepSpec::axis_overrides(std::size_t run, int dof) const {
  std::vector<std::string> o;
  const std::vector<std::string> k = keys(), v = values(run, dof);
  for (std::size_t i = 0; i < k.size(); ++i) o.push_back(k[i] + "=" + v[i]);
  return o;
}

std::vector<std::string> SweepSpec::overrides(std::size_t run, int dof) const {
  std::vector<std::string> o = fixed;
  for (std::string& a : axis_overrides(run, dof)) o.push_back(std::move(a));
  return o;
}

SweepSpec parse_sweep_spec(const std::string& text, const std::string& source, const std::string& base_dir) {
  const yaml::Field root = yaml::parse(text, source);
  root.expect_keys({"scenario", "seed", "runs", "set", "grid", "random", "traces", "measure", "dlcc"},
                   "a sweep spec mapping (docs/sweeps.md)");
  SweepSpec s;
  s.source = source;
  const yaml::Field scen = root.required("scenario");
  const std::string path = scen.string();
  if (path.empty()) scen.fail("a scenario file");
  const std::filesystem::path p(path);
  s.scenario_path = p.is_absolute() || base_dir.empty() ? path : (std::filesystem::path(base_dir) / p).string();
  if (const auto f = root.get("seed")) {
    const long long seed = f->integer();
    if (seed < 0) f->fail("a seed >= 0");
    s.seed = static_cast<std::uint64_t>(seed);
  }
  if (const auto f = root.get("runs")) {
    const long long n = f->integer();
    if (n < 1 || static_cast<std::size_t>(n) > kMaxRuns) f->fail(fmt::format("a run count of 1 to {}", kMaxRuns));
    s.draws = static_cast<long>(n);
    s.runs_given = true;
  }
  if (const auto f = root.get("set")) {
    for (const yaml::Field& e : f->elements(0, 10000, "overrides key=value")) {
      const std::string o = e.string();
      const std::size_t eq = o.find('=');
      if (eq == std::string::npos || eq == 0) e.fail("an override key=value", fmt::format("'{}'", o));
      check_key(e, o.substr(0, eq));
      // The value as the scenario reader will parse it, so that a bad one is refused here, at its line, and
      // not by every run.
      const std::string value = o.substr(eq + 1);
      if (value.find_first_not_of(" \t") == std::string::npos)
        e.fail("an override key=value with a value (null or ~ for an empty one)", fmt::format("'{}'", o));
      try {
        (void)yaml::parse(value, "--set " + o);
      } catch (const InputError& err) {
        e.fail("an override key=value whose value is YAML", fmt::format("'{}' ({})", o, err.what()));
      }
      s.fixed.push_back(o);
    }
  }
  std::vector<std::string> seen;
  const auto once = [&](const yaml::Field& f, const std::string& key) {
    check_key(f, key);
    for (const std::string& k : seen)
      if (k == key) f.fail("each key on one axis only", fmt::format("'{}' on a second axis", key));
    seen.push_back(key);
  };
  if (const auto f = root.get("grid")) {
    for (const auto& [key, value] : f->members("a mapping of keys to lists of values")) {
      once(value, key);
      s.grid.push_back(grid_axis(key, value));
    }
  }
  if (const auto f = root.get("random")) {
    for (const auto& [key, value] : f->members("a mapping of keys to distributions")) {
      once(value, key);
      s.random.push_back(random_axis(key, value));
    }
  }
  if (const auto f = root.get("traces")) s.traces = f->boolean();
  if (const auto f = root.get("measure"))
    s.measure = f->choice({"simulate", "dlcc"}) == "dlcc" ? SweepMeasure::dlcc : SweepMeasure::simulate;
  s.dlcc.threads = 1;
  if (const auto f = root.get("dlcc")) {
    if (s.measure != SweepMeasure::dlcc) f->fail("no dlcc options without measure: dlcc", "dlcc options");
    f->expect_keys({"criterion", "bound", "step", "tolerance", "max", "extra_steps", "window", "from_path_start"},
                   "a mapping of DLCC options");
    if (const auto w = f->get("window")) {
      const std::vector<double> v = w->numbers(2);
      s.dlcc.window_start_s = v[0];
      s.dlcc.window_end_s = v[1];
    }
    if (const auto v = f->get("from_path_start")) s.dlcc.from_path_start = v->boolean();
    if (const auto c = f->get("criterion")) {
      (void)parse_criterion(c->choice({"ptp", "tracking"}), s.dlcc.criterion);
      s.dlcc_criterion_given = true;
    }
    if (const auto b = f->get("bound")) {
      s.dlcc.bound_m = b->positive("m");
      s.dlcc_bound_given = true;
    }
    if (const auto v = f->get("step")) s.dlcc.step_kg = v->positive("kg");
    if (const auto v = f->get("tolerance")) s.dlcc.tolerance_kg = v->positive("kg");
    if (const auto v = f->get("max")) s.dlcc.max_kg = v->nonnegative("kg");
    if (const auto v = f->get("extra_steps")) {
      const long long n = v->integer();
      if (n < 0 || n > 1000) v->fail("0 to 1000 scan steps");
      s.dlcc.extra_steps = static_cast<int>(n);
    }
    const std::string bad = check_dlcc_options(s.dlcc);
    if (!bad.empty()) f->fail("DLCC options that can run", bad);
  }
  if (!s.random.empty() && !s.runs_given)
    root.fail("a run count 'runs' (the number of random draws)", "random axes without 'runs'");
  if (s.run_count() > kMaxRuns || s.run_count() == 0)
    root.fail(fmt::format("at most {} runs in all", kMaxRuns), fmt::format("{} grid points x {} runs",
                                                                            s.grid_points(), s.draws));
  return s;
}

std::string SweepSpec::canonical() const {
  std::string t = fmt::format("scenario={}\nseed={}\ndraws={}\n", scenario_path, seed, draws);
  for (const std::string& f : fixed) t += "set " + f + "\n";
  for (const SweepGridAxis& g : grid) {
    t += "grid " + g.key;
    for (const std::string& v : g.values) t += " | " + v;
    t += "\n";
  }
  for (const SweepRandomAxis& r : random)
    t += fmt::format("random {} {} {} {} {}\n", r.key, to_string(r.distribution), yaml::format_number(r.a),
                     yaml::format_number(r.b), r.per_joint);
  t += fmt::format("traces={}\nmeasure={}\n", traces, measure == SweepMeasure::dlcc ? "dlcc" : "simulate");
  if (measure == SweepMeasure::dlcc)
    t += fmt::format("dlcc {} {} {} {} {} {} {} {} {} {} {}\n", dlcc_criterion_given, to_string(dlcc.criterion),
                     dlcc_bound_given, yaml::format_number(dlcc.bound_m), yaml::format_number(dlcc.step_kg),
                     yaml::format_number(dlcc.tolerance_kg), yaml::format_number(dlcc.max_kg), dlcc.extra_steps,
                     yaml::format_number(dlcc.window_start_s),
                     std::isfinite(dlcc.window_end_s) ? yaml::format_number(dlcc.window_end_s) : std::string("inf"),
                     dlcc.from_path_start);
  return t;
}

SweepRandomAxis parse_random_axis(const std::string& key, const std::string& text, const std::string& source) {
  const yaml::Field f = yaml::parse(text, source);
  check_key(f, key);
  return random_axis(key, f);
}

SweepSpec load_sweep_spec(const std::string& path) {
  const std::string text = yaml::read_text_file(path, "sweep spec");
  return parse_sweep_spec(text, path, std::filesystem::path(path).parent_path().string());
}

}  // namespace ismc
