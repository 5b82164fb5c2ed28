// `ismc reproduce` as a user runs it (the built program, ISMC_BINARY): the report, every figure and data file
// it names, the tables against their CSVs, the paper's numbers, the embedded figures, Table 3 against an
// independent `ismc simulate` run, and the failure modes (no gnuplot, a foreign folder, an interrupt). The
// building blocks have their own tests beside io/ (text_format, document, csv_read, gnuplot, staged_directory).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "output_helpers.hpp"
#include <nlohmann/json.hpp>

#include "ismc/control/registry.hpp"
#include "ismc/core/errors.hpp"
#include "ismc/io/staged_directory.hpp"
#include "csv_text.hpp"
#include "program.hpp"

namespace {

using ismc::test::decode_base64;
using ismc::test::leftovers;

namespace fs = std::filesystem;
using ismc::test::column_index;
using ismc::test::parse_csv;
using ismc::test::slurp;

struct Proc {
  int code = -1;       // exit status, or -1 if killed by a signal
  int signal = 0;      // the signal that ended it
  std::string out, err;
};

/// Runs the ismc program with args; extra_env entries ("NAME=value") replace the environment's, and
/// unset names are removed. If interrupt_after_s > 0 the child gets SIGINT after that many seconds.
Proc run_ismc(const std::vector<std::string>& args, const fs::path& scratch,
              const std::vector<std::string>& extra_env = {}, const std::vector<std::string>& unset = {},
              double interrupt_after_s = 0.0) {
  const fs::path out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  std::vector<std::string> argv_s = {ISMC_BINARY};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<std::string> env_s;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string kv(*e);
    const std::string name = kv.substr(0, kv.find('='));
    bool drop = false;
    for (const std::string& u : unset) drop = drop || u == name;
    for (const std::string& x : extra_env) drop = drop || x.substr(0, x.find('=')) == name;
    if (!drop) env_s.push_back(kv);
  }
  env_s.insert(env_s.end(), extra_env.begin(), extra_env.end());
  std::vector<char*> argv, envp;
  for (std::string& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  for (std::string& s : env_s) envp.push_back(s.data());
  envp.push_back(nullptr);
  const std::string out_path = out.string(), err_path = err.string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!std::freopen(out_path.c_str(), "w", stdout) || !std::freopen(err_path.c_str(), "w", stderr)) ::_exit(120);
    ::execve(argv[0], argv.data(), envp.data());
    ::_exit(127);
  }
  if (interrupt_after_s > 0) {
    ::usleep(static_cast<useconds_t>(interrupt_after_s * 1e6));
    ::kill(pid, SIGINT);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  Proc p;
  if (WIFEXITED(status)) p.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) p.signal = WTERMSIG(status);
  p.out = slurp(out);
  p.err = slurp(err);
  return p;
}

// ---- Markdown tables and their CSVs ------------------------------------------------------------------------

std::vector<std::string> split_md_row(const std::string& line) {
  std::vector<std::string> cells;
  std::string cur;
  for (std::size_t i = 1; i < line.size(); ++i) {  // skip the leading '|'
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cur += '|';
      ++i;
    } else if (line[i] == '|') {
      const std::size_t a = cur.find_first_not_of(' '), b = cur.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? std::string() : cur.substr(a, b - a + 1));
      cur.clear();
    } else {
      cur += line[i];
    }
  }
  return cells;
}

/// The whole text as a finite number, if it is one.
bool as_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v);
}

/// Half a unit of the last digit the text shows ("0.0054" -> 5e-5, "4.40e-04" -> 5e-7, "12" -> 0.5).
double printed_resolution(const std::string& s) {
  const std::size_t e = s.find_first_of("eE");
  const std::string mant = s.substr(0, e);
  const std::size_t dot = mant.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mant.size() - dot - 1);
  const int exponent = e == std::string::npos ? 0 : std::atoi(s.c_str() + e + 1);
  return 0.5 * std::pow(10.0, exponent - decimals);
}

struct MdTable {
  std::string caption, csv;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

std::vector<MdTable> md_tables(const std::string& md) {
  std::vector<MdTable> out;
  std::istringstream in(md);
  std::string line, caption;
  MdTable cur;
  bool in_table = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '|') {
      if (!in_table) {
        cur = MdTable{};
        cur.caption = caption;
        cur.header = split_md_row(line);
        in_table = true;
      } else if (line.rfind("|---", 0) != 0) {
        cur.rows.push_back(split_md_row(line));
      }
      continue;
    }
    if (in_table && line.rfind("Table data: `", 0) == 0) {
      cur.csv = line.substr(13, line.find('`', 13) - 13);
      out.push_back(cur);
      in_table = false;
    } else if (!line.empty() && in_table) {
      in_table = false;
      out.push_back(cur);  // a table without its data line: caught by the test
    }
    if (line.rfind("**", 0) == 0) caption = line;
  }
  return out;
}

// ---- one run, checked in several ways (one test: the run takes tens of seconds) ------------------------------

fs::path dir_, base_;
std::string md_;
Proc run_;

void WritesTheReportAndNoStagingFolder() {
  EXPECT_GT(fs::file_size(dir_ / "report.md"), 2000u);
  EXPECT_GT(fs::file_size(dir_ / "report.html"), 2000u);
  EXPECT_TRUE(fs::exists(dir_ / ismc::report::kReportMark));
  EXPECT_TRUE(leftovers(dir_).empty());
  EXPECT_FALSE(fs::exists(dir_ / ".scratch"));
  EXPECT_NE(run_.out.find("report.md"), std::string::npos) << run_.out;
}

void EveryFigureAndDataFileNamedExistsAndIsNotEmpty() {
  const std::regex fig(R"(!\[[^\]]*\]\((figures/[^)]+\.png)\))");
  const std::regex data(R"(data: `(data/[^`<>]+\.csv)`)", std::regex::icase);
  std::set<std::string> figures, csvs;
  for (auto it = std::sregex_iterator(md_.begin(), md_.end(), fig); it != std::sregex_iterator(); ++it)
    figures.insert((*it)[1]);
  for (auto it = std::sregex_iterator(md_.begin(), md_.end(), data); it != std::sregex_iterator(); ++it)
    csvs.insert((*it)[1]);
  EXPECT_GE(figures.size(), 12u);
  EXPECT_GE(csvs.size(), 12u);
  for (const std::string& f : figures) {
    ASSERT_TRUE(fs::is_regular_file(dir_ / f)) << f;
    const std::string bytes = slurp(dir_ / f);
    EXPECT_GE(bytes.size(), 3000u) << f;
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << f;
  }
  for (const std::string& c : csvs) {
    ASSERT_TRUE(fs::is_regular_file(dir_ / c)) << c;
    EXPECT_GT(fs::file_size(dir_ / c), 0u) << c;
  }
  // Every file the run wrote is non-empty, every PNG is named in the report.
  int pngs = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir_)) {
    if (!e.is_regular_file()) continue;
    EXPECT_GT(e.file_size(), 0u) << e.path();
    if (e.path().extension() == ".png") {
      ++pngs;
      EXPECT_TRUE(figures.count(fs::relative(e.path(), dir_).string())) << e.path();
    }
  }
  EXPECT_EQ(pngs, static_cast<int>(figures.size()));
}

void TablesCarryTheNumbersOfTheirCsvFiles() {
  const std::vector<MdTable> tables = md_tables(md_);
  ASSERT_GE(tables.size(), 6u);
  int numbers = 0;
  for (const MdTable& t : tables) {
    ASSERT_FALSE(t.csv.empty()) << "table without data file: " << t.caption;
    const std::vector<std::vector<std::string>> csv = parse_csv(slurp(dir_ / t.csv));
    ASSERT_EQ(csv.size(), t.rows.size() + 1) << t.csv;
    EXPECT_EQ(csv[0], t.header) << t.csv;
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      ASSERT_EQ(t.rows[i].size(), csv[i + 1].size()) << t.csv << " row " << i;
      for (std::size_t j = 0; j < t.rows[i].size(); ++j) {
        const std::string& shown = t.rows[i][j];
        const std::string& exact = csv[i + 1][j];
        double a = 0, b = 0;
        if (as_number(shown, a)) {
          ASSERT_TRUE(as_number(exact, b)) << t.csv << ": '" << exact << "' is shown as the number " << shown;
          EXPECT_LE(std::abs(a - b), printed_resolution(shown) * (1 + 1e-9) + 1e-12 * std::abs(b))
              << t.csv << " row " << i << " column " << j << ": shown " << shown << ", CSV " << exact;
          ++numbers;
        } else {
          EXPECT_EQ(shown, exact) << t.csv << " row " << i << " column " << j;
        }
      }
    }
  }
  EXPECT_GT(numbers, 50);
}

void ThePapersNumbersStandBesideOurs() {
  for (const char* v : {"127.1296", "51.5406", "0.0054", "6.8886", "3.3870", "0.0023", "0.920", "0.700"})
    EXPECT_NE(md_.find(v), std::string::npos) << v;
  // Table 3 as a table: the paper's column next to ours.
  const std::vector<MdTable> tables = md_tables(md_);
  const MdTable* t3 = nullptr;
  for (const MdTable& t : tables)
    if (t.csv == "data/table3_two_link.csv") t3 = &t;
  ASSERT_NE(t3, nullptr);
  ASSERT_EQ(t3->rows.size(), 2u);
  EXPECT_EQ(t3->rows[0][0], "SMC");
  EXPECT_EQ(t3->rows[0][2], "127.1296");
  EXPECT_EQ(t3->rows[1][4], "3.3870");
  EXPECT_NE(md_.find("Run time:"), std::string::npos);
}

/// Seconds as the report prints a time of the reference ({:g}).
std::string fmt_seconds(double t) {
  std::ostringstream o;
  o << t;
  return o.str();
}

void Table3IsWhatIsmcSimulateGives() {
  // The same scenarios through `ismc simulate`: the report must carry that program's peak torques and error.
  const fs::path tmp = base_ / "sim";
  fs::create_directories(tmp);
  const std::vector<MdTable> tables = md_tables(md_);
  const MdTable* t3 = nullptr;
  for (const MdTable& t : tables)
    if (t.csv == "data/table3_two_link.csv") t3 = &t;
  ASSERT_NE(t3, nullptr);
  const std::vector<std::vector<std::string>> csv = parse_csv(slurp(dir_ / t3->csv));
  const char* files[2] = {"two_link_table3_smc.yaml", "two_link_table3_ismc.yaml"};
  for (int k = 0; k < 2; ++k) {
    const fs::path out = tmp / std::to_string(k);
    const Proc p = run_ismc({"simulate", (fs::path(ISMC_SOURCE_DIR) / "examples" / files[k]).string(), "--out",
                             out.string()},
                            tmp);
    ASSERT_EQ(p.code, 0) << p.err;
    const nlohmann::json s = nlohmann::json::parse(slurp(out / "summary.json"));
    EXPECT_DOUBLE_EQ(std::stod(csv[static_cast<std::size_t>(k + 1)][1]), s.at("max_abs_torque")[0].get<double>());
    EXPECT_DOUBLE_EQ(std::stod(csv[static_cast<std::size_t>(k + 1)][3]), s.at("max_abs_torque")[1].get<double>());
    // The maximum error over the stated span, the path's motion: recomputed here from trajectory.csv, up to the
    // last sample at which the desired tool point still moves (the report states that span in the column).
    std::vector<std::vector<std::string>> tr = parse_csv(slurp(out / "trajectory.csv"));
    while (!tr.empty() && tr.back().size() < tr.front().size()) tr.pop_back();  // a trailing empty line
    ASSERT_GT(tr.size(), 2u);
    const auto col = [&](const std::string& name) {
      const auto it = std::find(tr[0].begin(), tr[0].end(), name);
      EXPECT_NE(it, tr[0].end()) << name;
      return static_cast<std::size_t>(it - tr[0].begin());
    };
    const std::size_t t = col("t"), x = col("ee_x"), y = col("ee_y"), z = col("ee_z"), xd = col("ee_x_des"),
                      yd = col("ee_y_des"), zd = col("ee_z_des");
    std::size_t last_move = 1;
    for (std::size_t i = 2; i < tr.size(); ++i)
      if (tr[i][xd] != tr[i - 1][xd] || tr[i][yd] != tr[i - 1][yd] || tr[i][zd] != tr[i - 1][zd]) last_move = i;
    double worst = 0.0, whole = 0.0;
    for (std::size_t i = 1; i < tr.size(); ++i) {
      const double e = std::hypot(std::stod(tr[i][x]) - std::stod(tr[i][xd]), std::stod(tr[i][y]) - std::stod(tr[i][yd]),
                                  std::stod(tr[i][z]) - std::stod(tr[i][zd]));
      whole = std::max(whole, e);
      if (i <= last_move) worst = std::max(worst, e);
    }
    EXPECT_NEAR(std::stod(csv[static_cast<std::size_t>(k + 1)][5]), worst, 1e-12 + 1e-9 * worst);
    EXPECT_NEAR(whole, s.at("max_ee_error").get<double>(), 1e-12 + 1e-9 * whole);
    const std::string span = fmt_seconds(std::stod(tr[last_move][t]));
    EXPECT_NE(csv[0][5].find("t = 0 to " + span + " s"), std::string::npos) << csv[0][5] << " / " << span;
  }
}

void HtmlEmbedsEveryFigure() {
  const std::string html = slurp(dir_ / "report.html");
  const std::regex fig(R"(!\[[^\]]*\]\((figures/[^)]+\.png)\))");
  std::vector<std::string> figures;
  for (auto it = std::sregex_iterator(md_.begin(), md_.end(), fig); it != std::sregex_iterator(); ++it)
    figures.push_back((*it)[1]);
  const std::string key = "data:image/png;base64,";
  std::size_t pos = 0;
  std::size_t k = 0;
  while ((pos = html.find(key, pos)) != std::string::npos) {
    pos += key.size();
    const std::size_t end = html.find('"', pos);
    ASSERT_LT(k, figures.size());
    EXPECT_EQ(decode_base64(html.substr(pos, end - pos)), slurp(dir_ / figures[k])) << figures[k];
    ++k;
  }
  EXPECT_EQ(k, figures.size());
  EXPECT_EQ(html.find("<img src=\"figures/"), std::string::npos);  // nothing linked from outside the page
}

/// Section 7: the grid of each case is whole (every law x sensing x period once) and the ordering flags say what
/// the grid's numbers say.
void TheBoardSensingGridIsWholeAndItsFlagsAgree() {
  EXPECT_NE(md_.find("## 7. On the board's sensing"), std::string::npos);
  const auto column = [](const std::vector<std::string>& header, const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<std::size_t>(it - header.begin());
  };
  // (case, law, sensing, period) -> row of the grid CSV.
  std::map<std::string, std::vector<std::string>> cells;
  std::vector<std::string> header;
  for (const char* key : {"two_link", "iust6r_track"}) {
    const std::vector<std::vector<std::string>> csv =
        parse_csv(slurp(dir_ / (std::string("data/board_sensing_") + key + ".csv")));
    ASSERT_GT(csv.size(), 1u) << key;
    header = csv[0];
    const std::size_t law = column(header, "law"), sensing = column(header, "sensing"),
                      period = column(header, "period_ms");
    std::set<std::string> laws, sensings, periods;
    for (std::size_t i = 1; i < csv.size(); ++i) {
      laws.insert(csv[i][law]);
      sensings.insert(csv[i][sensing]);
      periods.insert(csv[i][period]);
      EXPECT_TRUE(cells.emplace(std::string(key) + "|" + csv[i][law] + "|" + csv[i][sensing] + "|" + csv[i][period],
                                csv[i])
                      .second)
          << key << " row " << i << " twice";
    }
    EXPECT_GE(laws.size(), 6u) << key;
    EXPECT_EQ(sensings.size(), 4u) << key;
    EXPECT_EQ(periods, (std::set<std::string>{"1", "2", "5"})) << key;
    EXPECT_EQ(csv.size() - 1, laws.size() * sensings.size() * periods.size()) << key;
  }
  const std::size_t avail = column(header, "available"), status = column(header, "status"),
                    peak = column(header, "peak_u_max_Nm"), err = column(header, "on_path_rms_error_m");
  const std::vector<std::vector<std::string>> ord = parse_csv(slurp(dir_ / "data/board_sensing_ordering.csv"));
  ASSERT_EQ(ord.size(), 1u + 2u * 4u * 3u);
  const std::size_t ex_flag = column(ord[0], "ISMC explicit below SMC"), im_flag = column(ord[0], "ISMC implicit below SMC");
  int holds = 0, fails = 0;
  for (std::size_t i = 1; i < ord.size(); ++i) {
    const std::string at = ord[i][0] + "|";
    const std::string rest = "|" + ord[i][1] + "|" + ord[i][2];
    const std::vector<std::string>& smc = cells.at(at + "SMC explicit" + rest);
    for (const auto& [law, col] : {std::pair<std::string, std::size_t>{"ISMC explicit", ex_flag}, {"ISMC implicit", im_flag}}) {
      const std::vector<std::string>& c = cells.at(at + law + rest);
      std::string expected;
      if (c[avail] != "yes" || smc[avail] != "yes") {
        expected = "not available in this build";
      } else {
        // A run that never came within the bound has no on-path error ("never on the path"): not below.
        const auto num = [](const std::string& x) {
          char* end = nullptr;
          const double v = std::strtod(x.c_str(), &end);
          return end == x.c_str() ? std::nan("") : v;
        };
        const bool below = c[status] == "ok" && smc[status] == "ok" && num(c[peak]) < num(smc[peak]) &&
                           num(c[err]) < num(smc[err]);
        expected = below ? "holds" : "fails";
        (below ? holds : fails)++;
      }
      EXPECT_EQ(ord[i][col], expected) << at << law << rest;
    }
  }
  EXPECT_GT(holds + fails, 0);  // the ideal and difference sensing run in every build
}

/// Section 8.1: the grid of Table 3 readings is whole, each complete reading's distance is what its six ratios
/// say, and the closest reading, re-run through `ismc simulate` with its overrides, gives the distance reported.
void TheTable3ReadingsAreWholeAndTheClosestReRuns() {
  EXPECT_NE(md_.find("## 8. How sure are these numbers"), std::string::npos);
  EXPECT_NE(md_.find("### 8.1 Table 3 over the unknown readings"), std::string::npos);
  const std::vector<std::vector<std::string>> csv = parse_csv(slurp(dir_ / "data/sure_table3_readings.csv"));
  ASSERT_GT(csv.size(), 2u);
  const std::vector<std::string>& h = csv[0];
  const auto col = [&h](const std::string& name) { return column_index(h, name); };
  // Every combination of the axes once.
  std::set<std::string> axes[5], combos;
  const char* axis_names[5] = {"centre_m", "radius_m", "revolution_s", "sample_ms", "sensing"};
  for (std::size_t i = 1; i < csv.size(); ++i) {
    std::string key;
    for (int a = 0; a < 5; ++a) {
      axes[a].insert(csv[i][col(axis_names[a])]);
      key += csv[i][col(axis_names[a])] + "|";
    }
    EXPECT_TRUE(combos.insert(key).second) << "row " << i << " twice";
  }
  std::size_t product = 1;
  for (const auto& a : axes) product *= a.size();
  EXPECT_EQ(csv.size() - 1, product);
  EXPECT_EQ(axes[4].size(), 2u);  // ideal and the board's sensing

  // The paper's Table 3 (published values) in the order of the ratio columns.
  const double paper[6] = {127.1296, 51.5406, 0.0054, 6.8886, 3.3870, 0.0023};
  const char* values[6] = {"smc_max_u1_Nm", "smc_max_u2_Nm", "smc_max_error_m",
                           "ismc_max_u1_Nm", "ismc_max_u2_Nm", "ismc_max_error_m"};
  const char* ratios[6] = {"ratio_smc_u1", "ratio_smc_u2", "ratio_smc_error",
                           "ratio_ismc_u1", "ratio_ismc_u2", "ratio_ismc_error"};
  std::size_t best = 0;
  double best_distance = INFINITY;
  int complete = 0;
  for (std::size_t i = 1; i < csv.size(); ++i) {
    const std::vector<std::string>& row = csv[i];
    if (row[col("smc_status")] != "ok" || row[col("ismc_status")] != "ok") {
      EXPECT_EQ(row[col("distance")], "") << "row " << i;
      continue;
    }
    ++complete;
    double d = 0.0;
    for (int k = 0; k < 6; ++k) {
      const double v = std::stod(row[col(values[k])]), r = std::stod(row[col(ratios[k])]);
      EXPECT_NEAR(r, v / paper[k], 1e-12 * r) << "row " << i << " " << ratios[k];
      d = std::max(d, std::abs(r - 1.0));
    }
    const double distance = std::stod(row[col("distance")]);
    EXPECT_NEAR(distance, d, 1e-12 * d) << "row " << i;
    EXPECT_EQ(row[col("all_within_10_percent")], distance <= 0.10 ? "yes" : "no") << "row " << i;
    if (distance < best_distance) best_distance = distance, best = i;
  }
  ASSERT_GT(complete, 0);
  const std::vector<std::string>& row = csv[best];
  EXPECT_NE(md_.find("(reading " + row[col("reading")] + " of the CSV)"), std::string::npos) << row[col("reading")];

  // The closest reading again, through the program a user runs.
  std::vector<std::string> overrides;
  {
    const std::string all = row[col("overrides")];
    std::size_t at = 0;
    while (at <= all.size()) {
      const std::size_t next = std::min(all.find("; ", at), all.size());
      overrides.push_back(all.substr(at, next - at));
      at = next + 2;
    }
  }
  const double motion_end = std::stod(row[col("motion_end_s")]);
  const fs::path tmp = base_ / "sure";
  fs::create_directories(tmp);
  const char* files[2] = {"two_link_table3_smc.yaml", "two_link_table3_ismc.yaml"};
  double ours[6];
  for (int k = 0; k < 2; ++k) {
    const fs::path out = tmp / std::to_string(k);
    std::vector<std::string> args = {"simulate", (fs::path(ISMC_SOURCE_DIR) / "examples" / files[k]).string(), "--out",
                                     out.string()};
    for (const std::string& o : overrides) {
      args.push_back("--set");
      args.push_back(o);
    }
    const Proc p = run_ismc(args, tmp);
    ASSERT_EQ(p.code, 0) << p.err;
    const nlohmann::json s = nlohmann::json::parse(slurp(out / "summary.json"));
    ours[3 * k] = s.at("max_abs_torque")[0].get<double>();
    ours[3 * k + 1] = s.at("max_abs_torque")[1].get<double>();
    // The largest tool error over the motion, from trajectory.csv.
    const std::vector<std::vector<std::string>> tr = parse_csv(slurp(out / "trajectory.csv"));
    ASSERT_GT(tr.size(), 2u);
    const auto c = [&tr](const std::string& name) {
      return static_cast<std::size_t>(std::find(tr[0].begin(), tr[0].end(), name) - tr[0].begin());
    };
    double worst = 0.0;
    for (std::size_t i = 1; i < tr.size() && std::stod(tr[i][c("t")]) <= motion_end + 1e-9; ++i) {
      double e2 = 0.0;
      for (const char* a : {"x", "y", "z"}) {
        const double d = std::stod(tr[i][c(std::string("ee_") + a)]) - std::stod(tr[i][c(std::string("ee_") + a + "_des")]);
        e2 += d * d;
      }
      worst = std::max(worst, std::sqrt(e2));
    }
    ours[3 * k + 2] = worst;
  }
  double d = 0.0;
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(ours[k], std::stod(row[col(values[k])]), 1e-12 * ours[k]) << values[k];
    d = std::max(d, std::abs(ours[k] / paper[k] - 1.0));
  }
  EXPECT_NEAR(d, best_distance, 1e-12 * d);
}

/// Splits a command line the way a shell does for the report's commands: words separated by spaces, double
/// quotes grouping a word with spaces in it.
std::vector<std::string> shell_words(const std::string& line) {
  std::vector<std::string> words;
  std::string cur;
  bool quoted = false, any = false;
  for (const char c : line) {
    if (c == '"') {
      quoted = !quoted;
      any = true;
    } else if (c == ' ' && !quoted) {
      if (any) words.push_back(cur);
      cur.clear();
      any = false;
    } else {
      cur += c;
      any = true;
    }
  }
  if (any) words.push_back(cur);
  return words;
}

/// Percentile p (%) of sorted v by linear interpolation between order statistics (numpy.percentile's default).
double numpy_percentile(const std::vector<double>& v, double p) {
  const double x = p / 100.0 * static_cast<double>(v.size() - 1);
  const double lo = std::floor(x);
  const std::size_t i = static_cast<std::size_t>(lo);
  return i + 1 < v.size() ? v[i] * (1.0 - (x - lo)) + v[i + 1] * (x - lo) : v.back();
}

/// Section 8.2: the band's table holds the percentiles, extremes and counts of the draws' CSVs; the first
/// point-to-point draw is what the printed `ismc dlcc --monte-carlo` command gives; one tracking draw, re-run by
/// `ismc dlcc --set` with its overrides and the printed search arguments, gives its capacity.
void TheDlccBandIsItsDrawsAndADrawReRuns() {
  EXPECT_NE(md_.find("### 8.2 The 6R DLCC over the unknown parameters"), std::string::npos);
  const std::vector<std::vector<std::string>> pct = parse_csv(slurp(dir_ / "data/sure_dlcc_band_percentiles.csv"));
  const std::vector<std::vector<std::string>> bind = parse_csv(slurp(dir_ / "data/sure_dlcc_band_binding.csv"));
  ASSERT_EQ(pct.size(), 3u);
  const auto col = column_index;
  const char* keys[2] = {"ptp", "tracking"};
  const double paper[2] = {0.920, 0.700};  // Sections 6.2.1 and 6.2.2 of the paper
  std::vector<std::vector<std::string>> draws[2];
  for (int c = 0; c < 2; ++c) {
    SCOPED_TRACE(keys[c]);
    draws[c] = parse_csv(slurp(dir_ / (std::string("data/sure_dlcc_band_") + keys[c] + ".csv")));
    const std::vector<std::vector<std::string>>& d = draws[c];
    ASSERT_GT(d.size(), 10u);
    const std::vector<std::string>& h = d[0];
    std::vector<double> kg;
    int touched = 0;
    std::map<std::string, int> kinds;
    for (std::size_t i = 1; i < d.size(); ++i) {
      EXPECT_EQ(d[i][col(h, "draw")], std::to_string(i - 1));
      if (d[i][col(h, "status")] != "ok") continue;
      kg.push_back(std::stod(d[i][col(h, "dlcc_kg")]));
      touched += d[i][col(h, "binding_bound_touched")] == "1" ? 1 : 0;
      std::string kind = d[i][col(h, "binding")];
      std::replace(kind.begin(), kind.end(), '_', ' ');
      if (d[i][col(h, "binding_joint")] != "0") kind += ", joint " + d[i][col(h, "binding_joint")];
      if (d[i][col(h, "binding")] == "torque_bound") kind += " (" + d[i][col(h, "binding_bound")] + " bound)";
      ++kinds[kind];
    }
    ASSERT_FALSE(kg.empty());
    std::sort(kg.begin(), kg.end());
    const std::vector<std::string>& row = pct[static_cast<std::size_t>(c + 1)];
    const std::vector<std::string>& ph = pct[0];
    EXPECT_EQ(row[col(ph, "draws searched")], std::to_string(kg.size()));
    const double p5 = numpy_percentile(kg, 5), p50 = numpy_percentile(kg, 50), p95 = numpy_percentile(kg, 95);
    EXPECT_NEAR(std::stod(row[col(ph, "5 % (kg)")]), p5, 1e-12);
    EXPECT_NEAR(std::stod(row[col(ph, "50 % (kg)")]), p50, 1e-12);
    EXPECT_NEAR(std::stod(row[col(ph, "95 % (kg)")]), p95, 1e-12);
    EXPECT_EQ(std::stod(row[col(ph, "min (kg)")]), kg.front());
    EXPECT_EQ(std::stod(row[col(ph, "max (kg)")]), kg.back());
    EXPECT_EQ(std::stod(row[col(ph, "paper (kg)")]), paper[c]);
    EXPECT_EQ(row[col(ph, "paper's value in the 5-95 % band")], paper[c] >= p5 && paper[c] <= p95 ? "yes" : "no");
    EXPECT_EQ(row[col(ph, "draws whose first failing run touched an eq. (4.1) bound")], std::to_string(touched));
    // The binding table counts the draws' binding constraints.
    const std::string title = c == 0 ? "point to point" : "tracking";
    std::map<std::string, int> listed;
    for (std::size_t i = 1; i < bind.size(); ++i)
      if (bind[i][0] == title) listed[bind[i][1]] = std::stoi(bind[i][2]);
    EXPECT_EQ(listed, kinds);
  }

  // The first point-to-point draw through the command the report prints (one draw of it: a draw depends on its
  // index, not on the count).
  std::smatch m;
  ASSERT_TRUE(std::regex_search(md_, m, std::regex("`ismc dlcc (examples/iust6r_ptp\\.yaml --monte-carlo [^`]*--out DIR)`")));
  std::vector<std::string> args = shell_words(m[1]);
  const fs::path tmp = base_ / "band";
  fs::create_directories(tmp);
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i].rfind("examples/", 0) == 0) args[i] = (fs::path(ISMC_SOURCE_DIR) / args[i]).string();
    if (args[i] == "DIR") args[i] = (tmp / "mc").string();
    if (i > 0 && args[i - 1] == "--monte-carlo") args[i] = "1";
  }
  args.insert(args.begin(), "dlcc");
  Proc p = run_ismc(args, tmp);
  ASSERT_EQ(p.code, 0) << p.err;
  const std::vector<std::vector<std::string>> runs = parse_csv(slurp(tmp / "mc" / "runs.csv"));
  ASSERT_GE(runs.size(), 2u);
  const std::vector<std::string>& dh = draws[0][0];
  int compared = 0;
  for (std::size_t j = 0; j < runs[0].size(); ++j) {
    const std::string name = runs[0][j] == "run" ? "draw" : runs[0][j];
    const auto it = std::find(dh.begin(), dh.end(), name);
    if (it == dh.end()) continue;
    const std::string& ours = draws[0][1][static_cast<std::size_t>(it - dh.begin())];
    const std::string& theirs = runs[1][j];
    double a = 0, b = 0;
    if (as_number(ours, a) && as_number(theirs, b))
      EXPECT_EQ(a, b) << name;
    else
      EXPECT_EQ(ours, theirs) << name;
    ++compared;
  }
  EXPECT_GE(compared, 20);  // the drawn values, status, dlcc_kg, the binding and the run count

  // The same draw from an `ismc sweep` spec with the command's seed, axes and search options (docs/sweeps.md).
  {
    std::string scenario, seed, random, dlcc;
    for (std::size_t i = 1; i + 1 < args.size(); ++i) {
      const std::string& a = args[i];
      const std::string& v = args[i + 1];
      if (i == 1) scenario = a;
      if (a == "--seed") seed = v;
      if (a == "--vary") random += "  " + v.substr(0, v.find('=')) + ": " + v.substr(v.find('=') + 1) + "\n";
      for (const auto& [flag, key] : std::vector<std::pair<std::string, std::string>>{
               {"--criterion", "criterion"}, {"--bound", "bound"}, {"--step", "step"}, {"--tolerance", "tolerance"},
               {"--max", "max"}, {"--extra-steps", "extra_steps"}})
        if (a == flag) dlcc += (dlcc.empty() ? "" : ", ") + key + ": " + v;
    }
    ASSERT_FALSE(seed.empty());
    const fs::path spec = tmp / "spec.yaml";
    std::ofstream(spec) << "scenario: " << scenario << "\nseed: " << seed << "\nruns: 1\nmeasure: dlcc\ndlcc: {"
                        << dlcc << "}\nrandom:\n"
                        << random;
    const Proc sw = run_ismc({"sweep", spec.string(), "--out", (tmp / "sweep").string(), "--threads", "1"}, tmp);
    ASSERT_EQ(sw.code, 0) << sw.err << slurp(spec);
    EXPECT_EQ(slurp(tmp / "sweep" / "runs.csv"), slurp(tmp / "mc" / "runs.csv"));
  }

  // The tracking draw nearest the median, through `ismc dlcc --set` with its overrides and the printed arguments.
  ASSERT_TRUE(std::regex_search(md_, m, std::regex("and `([^`]*)` for `iust6r_track_on_path\\.yaml`")));
  const std::vector<std::string> search = shell_words(m[1]);
  const std::vector<std::vector<std::string>>& td = draws[1];
  const std::size_t kg_col = col(td[0], "dlcc_kg"), ov_col = col(td[0], "overrides");
  std::vector<double> kg;
  for (std::size_t i = 1; i < td.size(); ++i)
    if (td[i][col(td[0], "status")] == "ok") kg.push_back(std::stod(td[i][kg_col]));
  std::sort(kg.begin(), kg.end());
  const double median = numpy_percentile(kg, 50);
  std::size_t pick = 0;
  for (std::size_t i = 1; i < td.size(); ++i)
    if (td[i][col(td[0], "status")] == "ok" &&
        (pick == 0 || std::abs(std::stod(td[i][kg_col]) - median) < std::abs(std::stod(td[pick][kg_col]) - median)))
      pick = i;
  ASSERT_GT(pick, 0u);
  args = {"dlcc", (fs::path(ISMC_SOURCE_DIR) / "examples/iust6r_track_on_path.yaml").string()};
  const std::string all = td[pick][ov_col];
  for (std::size_t at = 0; at <= all.size();) {
    const std::size_t next = std::min(all.find("; ", at), all.size());
    args.push_back("--set");
    args.push_back(all.substr(at, next - at));
    at = next + 2;
  }
  args.insert(args.end(), search.begin(), search.end());
  p = run_ismc(args, tmp);
  ASSERT_EQ(p.code, 0) << p.err;
  const nlohmann::json j = nlohmann::json::parse(p.out);
  EXPECT_EQ(j.at("dlcc_kg").get<double>(), std::stod(td[pick][kg_col])) << "draw " << td[pick][0];
  EXPECT_EQ(j.at("binding").at("constraint").get<std::string>(), td[pick][col(td[0], "binding")]);
  EXPECT_EQ(j.at("iterations").get<int>(), std::stoi(td[pick][col(td[0], "iterations")]));
  EXPECT_EQ(j.at("runs_at_bound").get<int>(), std::stoi(td[pick][col(td[0], "runs_at_bound")]));
}

/// Section 8.3: one row per law of the registry and sensing; "meets the budget" is what the numbers say against
/// the budget the text states; tuned gains that meet it are no worse than default gains that meet it (the start
/// is evaluation 0 of the tuning); and the tuned ISMC row on the board's sensing, re-run through `ismc simulate`
/// with the overrides the CSV gives, has the table's numbers.
void EveryLawWithTunedGainsIsWholeAndTheTunedRowReRuns() {
  EXPECT_NE(md_.find("### 8.3 Every law with tuned gains"), std::string::npos);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(md_, m, std::regex("--budget chattering_index=([0-9.]+) --budget torque_bounds")));
  const double budget = std::stod(m[1].str());
  ASSERT_TRUE(std::regex_search(md_, m, std::regex("at most ([0-9]+) closed-loop evaluations per tuning")));
  const int max_evals = std::stoi(m[1].str());
  const std::vector<std::vector<std::string>> csv = parse_csv(slurp(dir_ / "data/sure_fair_laws.csv"));
  ASSERT_GT(csv.size(), 1u);
  const std::vector<std::string>& h = csv[0];
  const auto col = [&h](const std::string& name) { return column_index(h, name); };
  std::set<std::string> rows, sensings;
  for (std::size_t i = 1; i < csv.size(); ++i) {
    rows.insert(csv[i][col("controller_type")] + "|" + csv[i][col("sensing")]);
    sensings.insert(csv[i][col("sensing")]);
  }
  EXPECT_EQ(sensings, (std::set<std::string>{"ideal", "board"}));
  for (const ismc::LawInfo& law : ismc::kLaws)
    for (const std::string& s : sensings) EXPECT_EQ(rows.count(std::string(law.keyword) + "|" + s), 1u) << law.keyword;
  EXPECT_EQ(csv.size() - 1, rows.size());

  const std::vector<std::string>* board_ismc = nullptr;
  int tuned_met = 0;
  for (std::size_t i = 1; i < csv.size(); ++i) {
    const std::vector<std::string>& row = csv[i];
    const std::string at = row[col("controller_type")] + " " + row[col("sensing")];
    ASSERT_NE(row[col("default_status")], "") << at;
    for (const std::string side : {"default", "tuned"}) {
      if (row[col(side + "_max_chattering_Nm_per_s")].empty()) {
        EXPECT_NE(row[col(side + "_meets_budget")], "yes") << at;
        continue;
      }
      const bool meets = std::stod(row[col(side + "_max_chattering_Nm_per_s")]) <= budget &&
                         std::stod(row[col(side + "_max_saturated_fraction")]) == 0.0;
      EXPECT_EQ(row[col(side + "_meets_budget")], meets ? "yes" : "no") << at << " " << side;
    }
    if (row[col("tuned_meets_budget")] != "yes") continue;
    ++tuned_met;
    EXPECT_LE(std::stoi(row[col("evaluations")]), max_evals) << at;
    EXPECT_LT(std::stoi(row[col("best_eval")]), std::stoi(row[col("evaluations")])) << at;
    if (row[col("default_meets_budget")] == "yes") {
      EXPECT_LE(std::stod(row[col("tuned_rms_error_m")]), std::stod(row[col("default_rms_error_m")])) << at;
    }
    if (row[col("controller_type")] == "ismc" && row[col("sensing")] == "board") board_ismc = &row;
  }
  EXPECT_GT(tuned_met, 0);
  ASSERT_NE(board_ismc, nullptr) << "the tuned ISMC on the board's sensing meets the budget (docs/tune.md)";
  const std::vector<std::string>& row = *board_ismc;

  // Re-run through the program a user runs, with the overrides of the CSV.
  std::vector<std::string> args = {"simulate", (fs::path(ISMC_SOURCE_DIR) / "examples" / "two_link_table3_ismc.yaml").string(),
                                   "--out", (base_ / "fair").string()};
  const std::string all = row[col("resimulate_overrides")];
  ASSERT_FALSE(all.empty());
  for (std::size_t at = 0; at <= all.size();) {
    const std::size_t next = std::min(all.find("; ", at), all.size());
    args.push_back("--set");
    args.push_back(all.substr(at, next - at));
    at = next + 2;
  }
  fs::create_directories(base_ / "fair_scratch");
  const Proc p = run_ismc(args, base_ / "fair_scratch");
  ASSERT_EQ(p.code, 0) << p.err;
  const nlohmann::json s = nlohmann::json::parse(slurp(base_ / "fair" / "summary.json"));
  double chatter = 0.0, saturated = 0.0;
  for (const auto& v : s.at("chattering_index")) chatter = std::max(chatter, v.get<double>());
  for (const auto& v : s.at("saturated_fraction")) saturated = std::max(saturated, v.get<double>());
  EXPECT_DOUBLE_EQ(s.at("max_ee_error").get<double>(), std::stod(row[col("tuned_max_error_m")]));
  EXPECT_DOUBLE_EQ(s.at("rms_ee_error").get<double>(), std::stod(row[col("tuned_rms_error_m")]));
  EXPECT_DOUBLE_EQ(chatter, std::stod(row[col("tuned_max_chattering_Nm_per_s")]));
  EXPECT_LE(chatter, budget);
  EXPECT_EQ(saturated, 0.0);
}


TEST(ReproduceReport, FullRunWritesAConsistentReport) {
  // Under AddressSanitizer the whole report (sections 8.1-8.3 add thousands of closed-loop runs and NLopt
  // tunings) runs past the test's 600 s timeout; the sanitizer tree runs the report's failure paths
  // (ReproduceFailure.*) and the building blocks, the Release tree the whole report.
  if (ISMC_SANITIZED) GTEST_SKIP() << "the whole report is checked in the Release tree";
  base_ = fs::temp_directory_path() / ("ismc_reproduce_" + std::to_string(::getpid()));
  fs::remove_all(base_);
  fs::create_directories(base_);
  dir_ = base_ / "rep";
  run_ = run_ismc({"reproduce", "--out", dir_.string()}, base_);
  ASSERT_EQ(run_.code, 0) << run_.err;
  md_ = slurp(dir_ / "report.md");
  {
    SCOPED_TRACE("WritesTheReportAndNoStagingFolder");
    WritesTheReportAndNoStagingFolder();
  }
  {
    SCOPED_TRACE("EveryFigureAndDataFileNamedExistsAndIsNotEmpty");
    EveryFigureAndDataFileNamedExistsAndIsNotEmpty();
  }
  {
    SCOPED_TRACE("TablesCarryTheNumbersOfTheirCsvFiles");
    TablesCarryTheNumbersOfTheirCsvFiles();
  }
  {
    SCOPED_TRACE("ThePapersNumbersStandBesideOurs");
    ThePapersNumbersStandBesideOurs();
  }
  {
    SCOPED_TRACE("Table3IsWhatIsmcSimulateGives");
    Table3IsWhatIsmcSimulateGives();
  }
  {
    SCOPED_TRACE("HtmlEmbedsEveryFigure");
    HtmlEmbedsEveryFigure();
  }
  {
    SCOPED_TRACE("TheBoardSensingGridIsWholeAndItsFlagsAgree");
    TheBoardSensingGridIsWholeAndItsFlagsAgree();
  }
  {
    SCOPED_TRACE("TheTable3ReadingsAreWholeAndTheClosestReRuns");
    TheTable3ReadingsAreWholeAndTheClosestReRuns();
  }
  {
    SCOPED_TRACE("TheDlccBandIsItsDrawsAndADrawReRuns");
    TheDlccBandIsItsDrawsAndADrawReRuns();
  }
  {
    SCOPED_TRACE("EveryLawWithTunedGainsIsWholeAndTheTunedRowReRuns");
    EveryLawWithTunedGainsIsWholeAndTheTunedRowReRuns();
  }
  fs::remove_all(base_);
}

// ---- the text follows the examples ---------------------------------------------------------------------------

/// Replaces the one occurrence of `from` in the file by `to`.
void edit_file(const fs::path& file, const std::string& from, const std::string& to) {
  std::string text = slurp(file);
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << file << ": " << from;
  ASSERT_EQ(text.find(from, at + 1), std::string::npos) << file << ": more than one " << from;
  text.replace(at, from.size(), to);
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
}

TEST(ReproduceReport, TheTextStatesWhatTheEditedExamplesRan) {
  // Another lambda for the two-link ISMC, and another end point B and motion time for the 6R point-to-point
  // run: the report must print the new values (and the paper's beside them), not the shipped ones.
  // A whole second report takes five minutes under the sanitizers; their check of the same code is
  // FullRunWritesAConsistentReport, so this test of the text runs in the Release tree only.
  if (ISMC_SANITIZED) GTEST_SKIP() << "the report's text is checked in the Release tree";
  const fs::path base = fs::temp_directory_path() / ("ismc_reproduce_edit_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const fs::path examples = base / "examples";
  fs::create_directories(base);
  fs::copy(fs::path(ISMC_SOURCE_DIR) / "examples", examples, fs::copy_options::recursive);
  edit_file(examples / "two_link_table3_ismc.yaml", "  lambda: 2 ", "  lambda: 3 ");
  edit_file(examples / "iust6r_ptp.yaml", "  to: [0.5264, 0.07115, 0.5885]", "  to: [0.5, 0.07115, 0.5885]");
  edit_file(examples / "iust6r_ptp.yaml", "  duration: 6\n", "  duration: 5\n");
  const fs::path out = base / "rep";
  const Proc p = run_ismc({"reproduce", "--examples", examples.string(), "--out", out.string()}, base);
  ASSERT_EQ(p.code, 0) << p.err;
  const std::string md = slurp(out / "report.md");
  const auto has = [&](const std::string& s) { return md.find(s) != std::string::npos; };
  // Section 6.1: the gains as run, and that they are not the paper's.
  EXPECT_TRUE(has("ISMC: lambda = 3, f_b = 250, alpha = 50, beta = 500, gamma = 10, eps = 0.5, not the paper's "
                  "gains of Section 6.1"));
  EXPECT_FALSE(has("ISMC: lambda = 2,"));
  // Section 6.2.1: the end point and the timing as run, the paper's beside them, and the DLCC read at the new end
  // of the motion.
  EXPECT_TRUE(has("to B(0.5, 0.07115, 0.5885) m in 5 s"));
  EXPECT_TRUE(has("then 2 s at rest (the paper's: A(0.0533, 0.4585, 0.4033) m to B(0.5264, 0.07115, 0.5885) m in 6 s)"));
  EXPECT_FALSE(has("to B(0.5264, 0.07115, 0.5885) m in 6 s by"));
  EXPECT_TRUE(has("| DLCC, ISMC, delta = 0.02 m at t = 5 s, the end of the motion (kg) |"));
  EXPECT_TRUE(has("Read at the end of the motion, t = 5 s, the DLCC is"));
  EXPECT_TRUE(has("at the last sample of the run, t = 7 s, 2 s after the motion ends"));
  fs::remove_all(base);
}

// ---- failure modes ------------------------------------------------------------------------------------------

class ReproduceFailure : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("ismc_reproduce_fail_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ReproduceFailure, MissingGnuplotIsExit6NamingIt) {
  const fs::path empty = dir_ / "empty_bin";
  fs::create_directories(empty);
  const fs::path out = dir_ / "rep";
  const Proc p = run_ismc({"reproduce", "--out", out.string()}, dir_, {"PATH=" + empty.string()}, {"ISMC_GNUPLOT"});
  EXPECT_EQ(p.code, static_cast<int>(ismc::ErrorKind::output)) << p.err;
  EXPECT_NE(p.err.find("gnuplot"), std::string::npos) << p.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(leftovers(out).empty());
}

TEST_F(ReproduceFailure, AFolderItDidNotWriteIsNotReplaced) {
  const fs::path out = dir_ / "mine";
  fs::create_directories(out);
  { std::ofstream(out / "keep.txt") << "precious\n"; }
  const Proc p = run_ismc({"reproduce", "--out", out.string()}, dir_);
  EXPECT_EQ(p.code, static_cast<int>(ismc::ErrorKind::output)) << p.err;
  EXPECT_EQ(slurp(out / "keep.txt"), "precious\n");
  EXPECT_TRUE(leftovers(out).empty());
}

TEST_F(ReproduceFailure, AnInterruptedRunLeavesNoReport) {
  const fs::path out = dir_ / "rep";
  const Proc p = run_ismc({"reproduce", "--out", out.string()}, dir_, {}, {}, 3.0);
  EXPECT_EQ(p.signal, SIGINT) << "exit " << p.code << ": " << p.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(leftovers(out).empty());
}

}  // namespace
