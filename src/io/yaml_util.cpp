#include "ismc/io/yaml_util.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <system_error>

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>

#include "ismc/core/errors.hpp"

namespace ismc::yaml {

namespace {

int line_of(const YAML::Node& n, int fallback) {
  if (!n.IsDefined()) return fallback;
  const YAML::Mark m = n.Mark();
  return m.is_null() ? fallback : m.line + 1;
}

std::string shorten(const std::string& s) {
  constexpr std::size_t kMax = 40;
  if (s.size() <= kMax) return s;
  return s.substr(0, kMax) + "...";
}

/// YAML 1.2 spellings of infinity and not-a-number, and the bare words strtod would take.
bool is_non_finite_spelling(std::string_view t) {
  if (!t.empty() && (t.front() == '+' || t.front() == '-')) t.remove_prefix(1);
  static constexpr std::string_view kWords[] = {".inf", ".Inf", ".INF", ".nan", ".NaN", ".NAN",
                                                "inf",  "Inf",  "INF",  "nan",  "NaN",  "NAN",
                                                "infinity", "Infinity", "INFINITY"};
  for (std::string_view w : kWords)
    if (t == w) return true;
  return false;
}

bool is_quoted(const YAML::Node& n) { return n.Tag() == "!"; }

std::string unit_suffix(std::string_view unit) {
  std::string s;
  if (!unit.empty()) {
    s.push_back(' ');
    s.append(unit);
  }
  return s;
}

std::string join(std::span<const std::string_view> items) {
  std::string out;
  for (std::string_view s : items) {
    if (!out.empty()) out += ", ";
    out += s;
  }
  return out;
}
std::string join(std::initializer_list<std::string_view> items) {
  return join(std::span<const std::string_view>(items.begin(), items.size()));
}

}  // namespace

// ---- documents ------------------------------------------------------------------------------------------

namespace {

[[noreturn]] void refuse_syntax(const std::string& source, const YAML::Mark& mark, std::string_view what,
                                std::string_view detail = "") {
  const int line = mark.is_null() ? 0 : mark.line + 1;
  const std::string where = line > 0 ? fmt::format("{}:{}", source, line) : source;
  const std::string col = mark.is_null() ? std::string() : fmt::format(" at column {}", mark.column + 1);
  throw InputError(ErrorKind::bad_file,
                   fmt::format("{}: document: expected valid YAML or JSON, found {}{}{}", where, what, col, detail));
}

/// Raised by the event pass when a document holds more than kMaxNodes nodes.
struct TooManyNodes {
  YAML::Mark mark;
};

/// Raised by the event pass for a scalar (a value or a key) that is not UTF-8 although the text is: yaml-cpp
/// 0.7 writes the escapes \N (U+0085) and \_ (U+00A0) as the single bytes 0x85 and 0xa0.
struct NotUtf8Scalar {
  YAML::Mark mark;
};

/// The index of the first byte of text that does not start a well-formed UTF-8 character (RFC 3629: the
/// shortest form only, no surrogates U+D800..U+DFFF, nothing above U+10FFFF), or npos.
std::size_t first_bad_utf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto b = static_cast<unsigned char>(text[i]);
    if (b < 0x80) {
      ++i;
      continue;
    }
    std::size_t n = 0;
    unsigned lo = 0x80, hi = 0xBF;
    if (b >= 0xC2 && b <= 0xDF) n = 1;
    else if (b == 0xE0) n = 2, lo = 0xA0;
    else if (b == 0xED) n = 2, hi = 0x9F;
    else if (b >= 0xE1 && b <= 0xEF) n = 2;
    else if (b == 0xF0) n = 3, lo = 0x90;
    else if (b >= 0xF1 && b <= 0xF3) n = 3;
    else if (b == 0xF4) n = 3, hi = 0x8F;
    if (n == 0 || i + n >= text.size()) return i;
    for (std::size_t k = 1; k <= n; ++k) {
      const auto c = static_cast<unsigned char>(text[i + k]);
      if (k == 1 ? (c < lo || c > hi) : (c < 0x80 || c > 0xBF)) return i;
    }
    i += n + 1;
  }
  return std::string_view::npos;
}

/// A control character no text file of ismc holds: C0 but tab, line feed and carriage return, and DEL
/// (YAML 1.2 forbids them in a stream, section 5.1, and XML 1.0 the C0 ones; yaml-cpp 0.7 reads a NUL byte as
/// the start of an escape: "8<NUL>N" becomes the bytes 0x38 0x85).
bool is_forbidden_control(unsigned char b) { return (b < 0x20 && b != '\t' && b != '\n' && b != '\r') || b == 0x7F; }

/// The event pass of parse(): counts the documents (at most 3 are asked for), notes where each starts and
/// counts the nodes, without building any. yaml-cpp 0.7 never consumes a ',' where a document or a value
/// would start ("," or "[a] ,"): its parser then hands out the same empty document again and again from the
/// same place (LoadAll loops and grows without bound), which this pass sees as two documents starting at the
/// same byte.
class DocumentScan : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;  ///< where each document starts (its --- or its first token)
  std::vector<YAML::Mark> roots;   ///< where each document's root node is

  void OnDocumentStart(const YAML::Mark& m) override { starts.push_back(m); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { count(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { count(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string& value) override {
    count(m);
    if (first_bad_utf8(value) != std::string_view::npos) throw NotUtf8Scalar{m};
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    count(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    count(m);
  }
  void OnMapEnd() override {}

 private:
  void count(const YAML::Mark& m) {
    if (roots.size() < starts.size()) roots.push_back(m);
    if (++nodes_ > kMaxNodes) throw TooManyNodes{m};
  }
  std::size_t nodes_ = 0;
};

}  // namespace

void check_text(std::string_view text, const std::string& source) {
  const std::size_t bad_utf8 = first_bad_utf8(text);
  std::size_t bad_control = std::string_view::npos;
  for (std::size_t i = 0; i < std::min(text.size(), bad_utf8); ++i)
    if (is_forbidden_control(static_cast<unsigned char>(text[i]))) {
      bad_control = i;
      break;
    }
  const std::size_t at = std::min(bad_utf8, bad_control);
  if (at == std::string_view::npos) return;
  const std::size_t nl = at == 0 ? std::string_view::npos : text.rfind('\n', at - 1);
  const std::size_t column = at - (nl == std::string_view::npos ? 0 : nl + 1) + 1;
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  const auto b = static_cast<unsigned char>(text[at]);
  throw InputError(ErrorKind::bad_file,
                   at == bad_control
                       ? fmt::format("{}:{}: document: expected text, found the control character 0x{:02x} at column {}",
                                     source, line, b, column)
                       : fmt::format("{}:{}: document: expected UTF-8 text, found the byte 0x{:02x} at column {}",
                                     source, line, b, column));
}

Field parse(const std::string& text, const std::string& source) {
  auto src = std::make_shared<const std::string>(source);
  check_text(text, source);
  YAML::Node root;
  try {
    DocumentScan scan;
    {
      std::istringstream in(text);
      YAML::Parser parser(in);
      while (scan.starts.size() < 3 && parser.HandleNextDocument(scan)) {
        const std::size_t n = scan.starts.size();
        if (n >= 2 && scan.starts[n - 1].pos == scan.starts[n - 2].pos) {
          const YAML::Mark at = scan.starts[n - 1];
          const std::size_t pos = static_cast<std::size_t>(at.pos);
          const std::string token = pos < text.size() ? fmt::format("'{}'", text[pos]) : std::string("a token");
          refuse_syntax(source, at, token + " where a document or a value was expected");
        }
      }
    }
    if (scan.starts.size() > 1) {
      const YAML::Mark& at = scan.roots.size() > 1 ? scan.roots[1] : scan.starts[1];
      const Field second(YAML::Node(), src, "", at.line + 1);
      second.fail("one document", "more than one document (separated by ---)");
    }
    if (!scan.starts.empty()) root = YAML::Load(text);
  } catch (const NotUtf8Scalar& e) {
    refuse_syntax(source, e.mark,
                  "a string that is not UTF-8 after its escapes (yaml-cpp 0.7 makes \\N and \\_ single bytes)",
                  "; write the character itself, or \\x85 or \\xa0");
  } catch (const TooManyNodes& e) {
    refuse_syntax(source, e.mark, fmt::format("more than {} nodes (values, lists and mappings) by this line", kMaxNodes));
  } catch (const YAML::Exception& e) {
    refuse_syntax(source, e.mark, "a syntax error", ": " + e.msg);
  }
  return Field(root, src, "", 1);
}

std::string read_text_file(const std::string& path, std::string_view what_for) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(st))
    throw InputError(ErrorKind::bad_file, fmt::format("{}: cannot read {}: no such file", path, what_for));
  if (std::filesystem::is_directory(st))
    throw InputError(ErrorKind::bad_file, fmt::format("{}: cannot read {}: it is a directory", path, what_for));
  if (!std::filesystem::is_regular_file(st))
    throw InputError(ErrorKind::bad_file, fmt::format("{}: cannot read {}: not a regular file", path, what_for));
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxFileBytes)
    throw InputError(ErrorKind::bad_file, fmt::format("{}: cannot read {}: expected at most {} bytes, found {}", path,
                                                      what_for, kMaxFileBytes, size));
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(ErrorKind::bad_file,
                     fmt::format("{}: cannot read {}: {}", path, what_for, std::strerror(errno)));
  // Read in pieces, at most one byte more than the limit: a file that grows while it is read is refused too.
  std::string text;
  char piece[65536];
  while (in && text.size() <= kMaxFileBytes) {
    in.read(piece, sizeof piece);
    text.append(piece, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw InputError(ErrorKind::bad_file, fmt::format("{}: cannot read {}: read error", path, what_for));
  if (text.size() > kMaxFileBytes)
    throw InputError(ErrorKind::bad_file, fmt::format("{}: cannot read {}: expected at most {} bytes, found more",
                                                      path, what_for, kMaxFileBytes));
  return text;
}

Field parse_file(const std::string& path) { return parse(read_text_file(path, "the file"), path); }

// ---- Field ----------------------------------------------------------------------------------------------

Field::Field(YAML::Node node, std::shared_ptr<const std::string> source, std::string path, int line)
    : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)), line_(line) {}

std::string Field::describe() const {
  if (is_null()) return "an empty value";
  if (is_map()) return node_.size() == 1 ? "a mapping of 1 key" : fmt::format("a mapping of {} keys", node_.size());
  if (is_list()) {
    const std::size_t n = node_.size();
    return n == 1 ? "a list of 1 element" : fmt::format("a list of {} elements", n);
  }
  if (is_quoted(node_)) return fmt::format("the string \"{}\"", shorten(node_.Scalar()));
  return fmt::format("'{}'", shorten(node_.Scalar()));
}

void Field::fail(std::string_view expected, std::string_view found) const {
  const std::string where = line_ > 0 ? fmt::format("{}:{}", *source_, line_) : *source_;
  throw InputError(ErrorKind::bad_file, fmt::format("{}: {}: expected {}, found {}", where,
                                                    path_.empty() ? "document" : path_, expected, found));
}

void Field::fail(std::string_view expected) const { fail(expected, describe()); }

Field Field::member(const YAML::Node& key, const YAML::Node& value) const {
  const std::string k = key.IsScalar() ? key.Scalar() : std::string("?");
  return Field(value, source_, path_.empty() ? k : path_ + "." + k, line_of(key, line_));
}

Field Field::element(std::size_t index, const YAML::Node& value) const {
  return Field(value, source_, fmt::format("{}[{}]", path_, index), line_of(value, line_));
}

void Field::expect_keys(std::initializer_list<std::string_view> allowed, std::string_view what_for) const {
  if (!is_map()) fail(what_for);
  std::map<std::string, int, std::less<>> seen;
  for (const auto& kv : node_) {
    const YAML::Node key = kv.first;
    if (!key.IsScalar()) {
      const Field k(key, source_, path_, line_of(key, line_));
      k.fail("keys that are names", "a key that is " + k.describe());
    }
    const std::string& k = key.Scalar();
    const Field f = member(key, kv.second);
    bool known = false;
    for (std::string_view a : allowed) known = known || (a == k);
    if (!known)
      f.fail(fmt::format("one of the keys {}", join(allowed)), fmt::format("the unknown key '{}'", shorten(k)));
    const auto [pos, inserted] = seen.emplace(k, f.line());
    if (!inserted) f.fail("each key once", fmt::format("'{}' again (first on line {})", k, pos->second));
  }
}

std::optional<Field> Field::get(std::string_view key) const {
  if (!is_map()) fail("a mapping");
  for (const auto& kv : node_)
    if (kv.first.IsScalar() && kv.first.Scalar() == key) return member(kv.first, kv.second);
  return std::nullopt;
}

std::vector<std::pair<std::string, Field>> Field::members(std::string_view what_for) const {
  if (!is_map()) fail(what_for);
  std::vector<std::pair<std::string, Field>> out;
  for (const auto& kv : node_) {
    const YAML::Node key = kv.first;
    if (!key.IsScalar()) {
      const Field k(key, source_, path_, line_of(key, line_));
      k.fail("keys that are names", "a key that is " + k.describe());
    }
    Field f = member(key, kv.second);
    for (const auto& [k, _] : out)
      if (k == key.Scalar()) f.fail("each key once", fmt::format("'{}' a second time", k));
    out.emplace_back(key.Scalar(), std::move(f));
  }
  return out;
}

Field Field::required(std::string_view key) const {
  if (auto f = get(key)) return *f;
  const std::string p = path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  Field(node_, source_, p, line_).fail(fmt::format("a value for '{}'", key), "none");
}

std::optional<Field> Field::one_of(std::initializer_list<std::string_view> keys, bool required) const {
  std::optional<Field> chosen;
  for (std::string_view k : keys) {
    std::optional<Field> f = get(k);
    if (!f) continue;
    if (chosen) {
      const Field& later = f->line() >= chosen->line() ? *f : *chosen;
      const Field& earlier = f->line() >= chosen->line() ? *chosen : *f;
      later.fail(fmt::format("only one of {}", join(keys)),
                 fmt::format("both {} (line {}) and {} (line {})", earlier.path(), earlier.line(), later.path(),
                             later.line()));
    }
    chosen = f;
  }
  if (!chosen && required) {
    const std::string p = path_.empty() ? std::string(*keys.begin()) : path_ + "." + std::string(*keys.begin());
    Field(node_, source_, p, line_).fail(fmt::format("a value for one of {}", join(keys)), "none");
  }
  return chosen;
}

std::vector<Field> Field::elements(std::size_t min_count, std::size_t max_count, std::string_view what) const {
  const std::string expected = min_count == max_count
                                   ? fmt::format("a list of {} {}", min_count, what)
                                   : fmt::format("a list of {} to {} {}", min_count, max_count, what);
  if (!is_list()) fail(expected);
  const std::size_t n = node_.size();
  if (n < min_count || n > max_count) fail(expected, describe());
  std::vector<Field> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(element(i, node_[i]));
  return out;
}

std::vector<Field> Field::elements(std::size_t count, std::string_view what) const {
  return elements(count, count, what);
}

double Field::number() const {
  if (!is_scalar() || is_quoted(node_)) fail("a number");
  const std::string& t = node_.Scalar();
  if (is_non_finite_spelling(t)) fail("a finite number", t);
  std::string_view s = t;
  if (s.size() > 1 && s.front() == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::general);
  if (ec == std::errc::result_out_of_range)
    fail("a number within the range of a double", fmt::format("'{}'", shorten(t)));
  if (ec != std::errc() || end != s.data() + s.size() || s.empty()) fail("a number");
  if (!std::isfinite(v)) fail("a finite number", t);
  return v;
}

std::optional<double> Field::number_or_null() const {
  if (is_null()) return std::nullopt;
  return number();
}

double Field::nonnegative(std::string_view unit) const {
  const double v = number();
  if (!(v >= 0.0)) fail(fmt::format("a number >= 0{}", unit_suffix(unit)), format_number(v));
  return v;
}

double Field::positive(std::string_view unit) const {
  const double v = number();
  if (!(v > 0.0)) fail(fmt::format("a number > 0{}", unit_suffix(unit)), format_number(v));
  return v;
}

double Field::number_in(double lo, double hi, std::string_view unit) const {
  const double v = number();
  if (!(v >= lo && v <= hi))
    fail(fmt::format("a number in [{}, {}]{}", format_number(lo), format_number(hi), unit_suffix(unit)),
         format_number(v));
  return v;
}

long long Field::integer() const {
  if (!is_scalar() || is_quoted(node_)) fail("an integer");
  std::string_view s = node_.Scalar();
  if (s.size() > 1 && s.front() == '+') s.remove_prefix(1);
  long long v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty()) fail("an integer");
  return v;
}

bool Field::boolean() const {
  if (is_scalar() && !is_quoted(node_)) {
    const std::string& t = node_.Scalar();
    if (t == "true" || t == "True" || t == "TRUE") return true;
    if (t == "false" || t == "False" || t == "FALSE") return false;
  }
  fail("true or false");
}

std::string Field::string() const {
  if (!is_scalar()) fail("a string");
  return node_.Scalar();
}

std::string Field::choice(std::initializer_list<std::string_view> choices) const {
  return choice(std::span<const std::string_view>(choices.begin(), choices.size()));
}

std::string Field::choice(std::span<const std::string_view> choices) const {
  const std::string expected = fmt::format("one of {}", join(choices));
  if (!is_scalar()) fail(expected);
  const std::string& t = node_.Scalar();
  for (std::string_view c : choices)
    if (t == c) return t;
  fail(expected);
}

std::vector<double> Field::numbers(std::size_t n) const {
  const std::vector<Field> el = elements(n, "numbers");
  std::vector<double> out;
  out.reserve(n);
  for (const Field& f : el) out.push_back(f.number());
  return out;
}

std::vector<double> Field::numbers_or_scalar(std::size_t n) const {
  if (is_scalar()) return std::vector<double>(n, number());
  if (!is_list()) fail(fmt::format("a number or a list of {} numbers", n));
  return numbers(n);
}

void Field::read_matrix(std::size_t rows, std::size_t cols, double* out, bool row_major) const {
  const std::string expected = fmt::format("a list of {} rows of {} numbers", rows, cols);
  if (!is_list()) fail(expected);
  const std::vector<Field> r = elements(rows, fmt::format("rows of {} numbers", cols));
  for (std::size_t i = 0; i < rows; ++i) {
    const std::vector<double> v = r[i].numbers(cols);
    for (std::size_t j = 0; j < cols; ++j) out[row_major ? i * cols + j : j * rows + i] = v[j];
  }
}

// ---- writing --------------------------------------------------------------------------------------------

std::string format_number(double v) { return fmt::format("{}", v); }

std::string format_string(std::string_view s) {
  bool plain = !s.empty() && (std::isalpha(static_cast<unsigned char>(s.front())) || s.front() == '_');
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    plain = plain && (std::isalnum(u) || c == '_' || c == '-' || c == '.');
  }
  static constexpr std::string_view kReserved[] = {"null", "Null", "NULL", "true", "True", "TRUE",
                                                   "false", "False", "FALSE", "y", "Y", "n", "N",
                                                   "yes", "Yes", "YES", "no", "No", "NO",
                                                   "on", "On", "ON", "off", "Off", "OFF"};
  for (std::string_view r : kReserved) plain = plain && s != r;
  if (plain) return std::string(s);
  std::string out = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"') out += "\\\"";
    else if (c == '\\') out += "\\\\";
    else if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (u < 0x20 || u == 0x7f) out += fmt::format("\\x{:02x}", u);
    else out += c;
  }
  out += '"';
  return out;
}

}  // namespace ismc::yaml
