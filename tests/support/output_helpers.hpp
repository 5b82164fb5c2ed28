#pragma once
// Helpers shared by the tests of output files: an independent base64 decoder (to check embedded figures
// against the encoder under test) and the staging folders a writer leaves beside its target.
#include <filesystem>
#include <string>
#include <vector>

namespace ismc::test {

/// Standard base64 decoding (RFC 4648 alphabet, stops at '=' or any other character), written independently
/// of the encoder under test.
inline std::string decode_base64(const std::string& in) {
  std::string out;
  int val = 0, bits = -8;
  for (const char c : in) {
    int d = -1;
    if (c >= 'A' && c <= 'Z') d = c - 'A';
    else if (c >= 'a' && c <= 'z') d = c - 'a' + 26;
    else if (c >= '0' && c <= '9') d = c - '0' + 52;
    else if (c == '+') d = 62;
    else if (c == '/') d = 63;
    else break;
    val = (val << 6) + d;
    bits += 6;
    if (bits >= 0) {
      out.push_back(static_cast<char>((val >> bits) & 0xFF));
      bits -= 8;
    }
  }
  return out;
}

/// Folders beside `target` whose names start with target's name and ".tmp-" or ".old-".
inline std::vector<std::filesystem::path> leftovers(const std::filesystem::path& target) {
  std::vector<std::filesystem::path> v;
  const std::string stem = target.filename().string();
  for (const auto& e : std::filesystem::directory_iterator(target.parent_path())) {
    const std::string n = e.path().filename().string();
    if (n.rfind(stem + ".tmp-", 0) == 0 || n.rfind(stem + ".old-", 0) == 0) v.push_back(e.path());
  }
  return v;
}

}  // namespace ismc::test
