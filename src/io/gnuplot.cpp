// gnuplot for the report figures: finding it, writing a script for a Figure, running it (io/gnuplot.hpp).
#include "ismc/io/gnuplot.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include <fmt/format.h>

#include "ismc/core/errors.hpp"
#include "ismc/run/interrupt.hpp"

namespace ismc::report {

namespace fs = std::filesystem;

namespace {

/// Runs argv[0] (a path) with the working directory `workdir`; stdout and stderr go to `output`.
/// Returns the exit status, or -1 if the program could not be started.
int run_process(const std::vector<std::string>& argv, const fs::path& workdir, std::string& output) {
  int fds[2];
  if (::pipe(fds) != 0) return -1;
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const std::string dir = workdir.string();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return -1;
  }
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec. It dies with ismc, even on SIGKILL.
    if (!set_death_signal(parent)) ::_exit(125);
    ::close(fds[0]);
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(fds[1], STDERR_FILENO);
    ::close(fds[1]);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    if (!dir.empty() && ::chdir(dir.c_str()) != 0) ::_exit(126);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  const KillOnStop stop_guard(pid, false);
  ::close(fds[1]);
  char buf[4096];
  while (true) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n > 0) {
      output.append(buf, static_cast<std::size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;
    }
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

/// A gnuplot single-quoted string ('' stands for a quote inside).
std::string q(std::string_view s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string last_lines(const std::string& text, std::size_t n) {
  std::size_t pos = text.size();
  for (std::size_t k = 0; k <= n && pos > 0; ++k) {
    const std::size_t p = text.rfind('\n', pos - 1);
    if (p == std::string::npos) return text;
    if (k < n) pos = p;
  }
  return text.substr(pos);
}

}  // namespace

std::optional<fs::path> find_program(std::string_view name) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::string_view rest(path);
  while (true) {
    const std::size_t colon = rest.find(':');
    const std::string_view dir = rest.substr(0, colon);
    if (!dir.empty()) {
      const fs::path p = fs::path(std::string(dir)) / std::string(name);
      std::error_code ec;
      if (fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0) return p;
    }
    if (colon == std::string_view::npos) break;
    rest.remove_prefix(colon + 1);
  }
  return std::nullopt;
}

fs::path require_gnuplot() {
  if (const char* env = std::getenv("ISMC_GNUPLOT"); env != nullptr && env[0] != '\0') {
    const fs::path p(env);
    std::error_code ec;
    if (fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0) return p;
    throw InputError(ErrorKind::output,
                     fmt::format("gnuplot not found: ISMC_GNUPLOT={} is not an executable file", p.string()));
  }
  if (std::optional<fs::path> p = find_program("gnuplot")) return *p;
  throw InputError(ErrorKind::output,
                   "gnuplot not found on PATH: the report's figures are drawn with gnuplot (Debian package "
                   "gnuplot-nox: apt-get install gnuplot-nox), or set ISMC_GNUPLOT to its path");
}

std::string png_terminal(const fs::path& gnuplot) {
  std::string out;
  run_process({gnuplot.string(), "-e", "set terminal"}, {}, out);
  return out.find("pngcairo") != std::string::npos ? "pngcairo" : "png";
}

std::string gnuplot_script(const Figure& fig, std::string_view terminal) {
  std::string s;
  if (terminal == "pngcairo")
    s += fmt::format("set terminal pngcairo size {},{} enhanced font 'DejaVu Sans,11' linewidth 1\n", fig.width,
                     fig.height);
  else
    s += fmt::format("set terminal png size {},{} enhanced font 'DejaVuSans,10'\n", fig.width, fig.height);
  s += "set output " + q(fig.png) + "\n";
  s += "set encoding utf8\nset datafile separator comma\nset datafile columnheaders\n";
  s += "set grid lc rgb '#d9d9d9' lw 1\nset border lw 1.2\nset tics nomirror out\nset mxtics\nset mytics\n";
  s += "set key box lc rgb '#aaaaaa' opaque samplen 2.5 spacing 1.1 width 1 font ',10'\n";
  const bool multi = fig.panels.size() > 1;
  if (multi) {
    s += fmt::format("set multiplot layout {},{}", fig.rows, fig.cols);
    if (!fig.title.empty()) s += " title " + q(fig.title) + " font ',13'";
    s += "\n";
  } else if (!fig.title.empty() && !fig.panels.empty() && fig.panels.front().title.empty()) {
    s += "set title " + q(fig.title) + " font ',13'\n";
  }
  for (const Panel& p : fig.panels) {
    s += "unset logscale\nset autoscale\nset size noratio\nunset label\n";
    if (!p.title.empty()) s += "set title " + q(p.title) + " font ',12'\n";
    else if (multi) s += "unset title\n";
    s += "set xlabel " + q(p.xlabel) + "\nset ylabel " + q(p.ylabel) + "\n";
    if (p.three_d) s += "set zlabel " + q(p.zlabel) + " rotate parallel\nset view 60,30\nset ticslevel 0\n";
    if (p.log_y) s += "set logscale y\nset format y '10^{%L}'\n";
    else s += "set format y '% h'\n";
    if (p.equal_axes) s += p.three_d ? "set view equal xyz\n" : "set size ratio -1\n";
    if (p.xrange) s += fmt::format("set xrange [{}:{}]\n", p.xrange->first, p.xrange->second);
    if (p.yrange) s += fmt::format("set yrange [{}:{}]\n", p.yrange->first, p.yrange->second);
    if (p.key == "off") s += "unset key\n";
    else s += "set key " + p.key + "\n";
    if (!p.extra.empty()) s += p.extra + (p.extra.ends_with('\n') ? "" : "\n");
    std::vector<std::string> items;
    for (const Series& x : p.series) {
      std::string it = q(x.csv) + " using " + x.columns + " with " + x.style;
      if (x.style.rfind("labels", 0) == 0) {
        it += " tc rgb " + q(x.colour);  // text has no line width or dash
      } else {
        if (x.style.find("points") != std::string::npos) it += " pt 7 ps 0.8";
        it += fmt::format(" lw {} dt {} ", x.width, x.dash);
        it += x.palette ? std::string("lc palette") : "lc rgb " + q(x.colour);
      }
      it += x.title.empty() ? " notitle" : " title " + q(x.title);
      items.push_back(std::move(it));
    }
    if (!p.three_d)
      for (const HLine& h : p.hlines)
        items.push_back(fmt::format("{} with lines lw 1.2 dt {} lc rgb {} {}", h.y, h.dash, q(h.colour),
                                    h.title.empty() ? std::string("notitle") : "title " + q(h.title)));
    s += p.three_d ? "splot " : "plot ";
    for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", \\\n     " : "") + items[i];
    s += "\n";
    if (p.three_d) s += "unset zlabel\nset view 60,30\nset view noequal\n";
  }
  if (multi) s += "unset multiplot\n";
  s += "set output\n";
  return s;
}

void run_gnuplot(const fs::path& gnuplot, const fs::path& script, const fs::path& workdir,
                 const fs::path& expected_png) {
  std::string out;
  const int rc = run_process({gnuplot.string(), script.string()}, workdir, out);
  std::error_code ec;
  const fs::path png = expected_png.is_absolute() ? expected_png : workdir / expected_png;
  const bool written = fs::is_regular_file(png, ec) && fs::file_size(png, ec) > 0;
  if (rc == 0 && written) return;
  if (rc == -1)
    throw InputError(ErrorKind::output, fmt::format("cannot run gnuplot ({}): {}", gnuplot.string(), std::strerror(errno)));
  throw InputError(ErrorKind::output,
                   fmt::format("gnuplot ({}) failed on {} (exit {}{}): {}", gnuplot.string(), script.string(), rc,
                               written ? "" : ", no image written", last_lines(out, 6)));
}

}  // namespace ismc::report
