#pragma once
// The live processes of this machine as /proc lists them, for the tests of kill safety (docs/reliability.md):
// which children a process has, and whether a process has ended.
#include <sys/types.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace ismc::test {

/// One process of /proc/<pid>/stat: its pid, name (comm), state letter and parent.
struct ProcessInfo {
  pid_t pid = 0;
  std::string comm;
  char state = 0;
  pid_t ppid = 0;
};

/// Every process that is not a zombie.
inline std::vector<ProcessInfo> live_processes() {
  std::vector<ProcessInfo> out;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream st(e.path() / "stat");
    std::string line;
    if (!std::getline(st, line)) continue;
    const std::size_t open = line.find('('), close = line.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    ProcessInfo p;
    long ppid = 0;
    if (std::sscanf(line.c_str() + close + 1, " %c %ld", &p.state, &ppid) != 2 || p.state == 'Z') continue;
    p.pid = static_cast<pid_t>(std::stol(name));
    p.ppid = static_cast<pid_t>(ppid);
    p.comm = line.substr(open + 1, close - open - 1);
    out.push_back(p);
  }
  return out;
}

/// The live children of `parent` (with comm equal to `comm` when it is not empty).
inline std::vector<pid_t> live_children(pid_t parent, const std::string& comm = "") {
  std::vector<pid_t> out;
  for (const ProcessInfo& p : live_processes())
    if (p.ppid == parent && (comm.empty() || p.comm == comm)) out.push_back(p.pid);
  return out;
}

/// Whether pid has ended (no such process, or a zombie waiting for its parent).
inline bool process_gone(pid_t pid) {
  for (const ProcessInfo& p : live_processes())
    if (p.pid == pid) return false;
  return true;
}

}  // namespace ismc::test
