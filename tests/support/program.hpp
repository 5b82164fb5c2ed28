#pragma once
// Helpers shared by the tests that run the built ismc program (ISMC_BINARY) as a user does: a file's bytes,
// shell quoting, and one run of the program with its exit code and captured output.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace ismc::test {

/// The bytes of a file ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// s as one single-quoted shell word.
inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// What a run of the program gave: its exit code (-1 if a signal ended it), stdout and stderr.
struct Outcome {
  int code = -1;
  std::string out, err;
};

/// Runs `program args...` through the shell, capturing stdout and stderr in files of `capture_dir`.
inline Outcome run_program(const std::string& program, const std::vector<std::string>& args,
                           const std::filesystem::path& capture_dir) {
  std::string cmd = quote(program);
  for (const std::string& a : args) cmd.append(1, ' ').append(quote(a));
  const std::filesystem::path o = capture_dir / "stdout.txt", e = capture_dir / "stderr.txt";
  cmd += " >" + quote(o.string()) + " 2>" + quote(e.string());
  const int status = std::system(cmd.c_str());
  Outcome r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(o);
  r.err = slurp(e);
  return r;
}

}  // namespace ismc::test
