// gnuplot for the report figures (io/gnuplot.hpp): the script a figure becomes, finding programs on PATH,
// ISMC_GNUPLOT, and a real gnuplot run that writes the PNG (or fails naming the script).
#include "ismc/io/gnuplot.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "ismc/core/errors.hpp"
#include "ismc/io/staged_directory.hpp"
#include "processes.hpp"

namespace {

namespace fs = std::filesystem;

ismc::report::Figure two_panel_figure() {
  ismc::report::Figure f;
  f.png = "figures/f.png";
  f.width = 640;
  f.height = 480;
  f.rows = 2;
  f.title = "It's a title";
  ismc::report::Panel p;
  p.xlabel = "t (s)";
  p.ylabel = "u (N m)";
  p.log_y = true;
  ismc::report::Series s;
  s.csv = "data/f.csv";
  s.columns = "1:2";
  s.title = "SMC";
  s.colour = "#d62728";
  p.series.push_back(s);
  p.hlines.push_back({0.5, "bound", "#7f7f7f", 2});
  f.panels = {p, p};
  f.panels[1].log_y = false;
  f.panels[1].xrange = std::make_pair(5.0, 5.1);
  return f;
}

TEST(GnuplotScript, DescribesTheFigure) {
  const std::string s = ismc::report::gnuplot_script(two_panel_figure(), "pngcairo");
  EXPECT_EQ(s.rfind("set terminal pngcairo size 640,480", 0), 0u) << s;
  EXPECT_NE(s.find("set output 'figures/f.png'\n"), std::string::npos);
  EXPECT_NE(s.find("set multiplot layout 2,1 title 'It''s a title'"), std::string::npos);  // quote doubled
  EXPECT_NE(s.find("set logscale y\n"), std::string::npos);
  EXPECT_NE(s.find("set xrange [5:5.1]\n"), std::string::npos);
  EXPECT_NE(s.find("plot 'data/f.csv' using 1:2 with lines lw 1.5 dt 1 lc rgb '#d62728' title 'SMC', \\\n"
                   "     0.5 with lines lw 1.2 dt 2 lc rgb '#7f7f7f' title 'bound'\n"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("unset multiplot\nset output\n"), std::string::npos);
  const std::string g = ismc::report::gnuplot_script(two_panel_figure(), "png");
  EXPECT_EQ(g.rfind("set terminal png size 640,480", 0), 0u) << g;
}

TEST(GnuplotProgram, FindsProgramsOnThePathAndHonoursIsmcGnuplot) {
  ASSERT_TRUE(ismc::report::find_program("sh").has_value());
  EXPECT_FALSE(ismc::report::find_program("no-such-program-ismc").has_value());
  const char* old = std::getenv("ISMC_GNUPLOT");
  const std::string saved = old != nullptr ? old : "";
  ::setenv("ISMC_GNUPLOT", "/nonexistent/gnuplot", 1);
  try {
    (void)ismc::report::require_gnuplot();
    ADD_FAILURE() << "expected InputError";
  } catch (const ismc::InputError& e) {
    EXPECT_EQ(e.kind(), ismc::ErrorKind::output);
    EXPECT_NE(std::string(e.what()).find("ISMC_GNUPLOT=/nonexistent/gnuplot"), std::string::npos) << e.what();
  }
  if (old != nullptr)
    ::setenv("ISMC_GNUPLOT", saved.c_str(), 1);
  else
    ::unsetenv("ISMC_GNUPLOT");
}

TEST(GnuplotProgram, DrawsAFigureAndReportsAFailingScript) {
  const fs::path gnuplot = ismc::report::require_gnuplot();  // the report needs it (scripts/install-deps)
  const fs::path dir = fs::temp_directory_path() / ("ismc_gnuplot_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ismc::report::write_text(dir / "data" / "f.csv", "t,u\n0,1\n1,2\n2,0.7\n");
  const std::string terminal = ismc::report::png_terminal(gnuplot);
  EXPECT_TRUE(terminal == "pngcairo" || terminal == "png") << terminal;
  ismc::report::write_text(dir / "f.gp", ismc::report::gnuplot_script(two_panel_figure(), terminal));
  fs::create_directories(dir / "figures");
  ismc::report::run_gnuplot(gnuplot, dir / "f.gp", dir, "figures/f.png");
  const std::string png = ismc::report::read_bytes(dir / "figures" / "f.png");
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  ismc::report::write_text(dir / "bad.gp", "set output 'figures/g.png'\nplot 'data/missing.csv' using 1:2\n");
  try {
    ismc::report::run_gnuplot(gnuplot, dir / "bad.gp", dir, "figures/g.png");
    ADD_FAILURE() << "expected InputError";
  } catch (const ismc::InputError& e) {
    EXPECT_EQ(e.kind(), ismc::ErrorKind::output);
    EXPECT_NE(std::string(e.what()).find("bad.gp"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(GnuplotProgram, GnuplotDiesWithItsParentEvenOnSigkill) {
  const fs::path gnuplot = ismc::report::require_gnuplot();
  const fs::path dir = fs::temp_directory_path() / ("ismc_gnuplot_kill_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ismc::report::write_text(dir / "slow.gp", "pause 60\n");
  const pid_t parent = ::fork();
  ASSERT_GE(parent, 0);
  if (parent == 0) {
    try {
      ismc::report::run_gnuplot(gnuplot, dir / "slow.gp", dir, "never.png");
    } catch (...) {
    }
    ::_exit(0);
  }
  pid_t child = 0;
  for (int i = 0; i < 500 && child == 0; ++i) {
    const std::vector<pid_t> c = ismc::test::live_children(parent, gnuplot.filename().string().substr(0, 15));
    if (!c.empty()) child = c.front();
    if (child == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_NE(child, 0) << "gnuplot did not start";
  ::kill(parent, SIGKILL);
  ::waitpid(parent, nullptr, 0);
  bool dead = false;
  for (int i = 0; i < 200 && !dead; ++i) {
    dead = ismc::test::process_gone(child);
    if (!dead) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(dead) << "gnuplot " << child << " outlived the killed ismc";
  if (!dead) ::kill(child, SIGKILL);
  fs::remove_all(dir);
}

}  // namespace
