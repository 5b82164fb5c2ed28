#pragma once
/// @file
/// A thin checked layer over yaml-cpp for the input files of ismc (model files, scenario files). Every value
/// is read through a Field that knows the file, the line and the dotted path that name it ("links[2].inertia"),
/// so that every refusal has the form
///
///     FILE:LINE: FIELD: expected WHAT, found WHAT-CAME
///
/// and is thrown as InputError(ErrorKind::bad_file). JSON is read too (JSON is YAML). Numbers must be plain
/// (unquoted) scalars and finite; maps are checked for unknown and repeated keys with expect_keys().

#include <cstddef>
#include <initializer_list>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

namespace ismc::yaml {

class Field;

/// Largest input file read (model, scenario, sweep spec, URDF): 16 MiB, far above any hand-written file.
inline constexpr std::size_t kMaxFileBytes = std::size_t{16} << 20;
/// Most nodes (scalars, lists, mappings) in one document: a model or a scenario has a few hundred.
inline constexpr std::size_t kMaxNodes = 100000;

/// Parses one YAML (or JSON) document. Refused with the line (and column): text that is not UTF-8 or holds a
/// control byte (check_text), a string that is not UTF-8 after its escapes (yaml-cpp 0.7 writes \N and \_
/// as the single bytes 0x85 and 0xa0), a syntax error, a ',' where a document or a value would start (yaml-cpp
/// 0.7 would loop on it), more than kMaxNodes nodes (counted before any is built) and more than one document.
/// An empty document gives a null root.
Field parse(const std::string& text, const std::string& source);

/// Reads and parses a file; an unreadable or missing file is refused naming the path.
Field parse_file(const std::string& path);

/// Reads a whole file into a string; refuses (bad_file, naming the path and what_for) a missing file, a
/// directory, anything that is not a regular file (a device, a FIFO) and a file over kMaxFileBytes.
std::string read_text_file(const std::string& path, std::string_view what_for);

/// Refuses (bad_file, "SOURCE:LINE: document: expected UTF-8 text, found the byte 0x.. at column C") text that
/// is not well-formed UTF-8 (RFC 3629: shortest forms, no surrogates, nothing above U+10FFFF), and ("expected
/// text, found the control character 0x.. at column C") a control byte: C0 but tab, line feed and carriage
/// return, and DEL (YAML 1.2 and XML 1.0 forbid them; yaml-cpp 0.7 reads a NUL as the start of an escape).
void check_text(std::string_view text, const std::string& source);

/// One node of a parsed document with its file, line (1-based) and path.
class Field {
 public:
  Field(YAML::Node node, std::shared_ptr<const std::string> source, std::string path, int line);

  const YAML::Node& node() const noexcept { return node_; }
  const std::string& source() const noexcept { return *source_; }
  /// Dotted path with list indices counted from 0 ("links[2].motor.stall_torque"); empty at the top level.
  const std::string& path() const noexcept { return path_; }
  /// 1-based line of the field (of its key, for a map member); 0 if unknown.
  int line() const noexcept { return line_; }

  bool is_null() const noexcept { return node_.IsNull() || !node_.IsDefined(); }
  bool is_map() const noexcept { return node_.IsMap(); }
  bool is_list() const noexcept { return node_.IsSequence(); }
  bool is_scalar() const noexcept { return node_.IsScalar(); }

  /// What the node is, for the "found" part of a message: "'abc'", "the string \"1.5\"", "a list of 2
  /// elements", "a mapping", "an empty value".
  std::string describe() const;

  /// Throws InputError(bad_file): "FILE:LINE: PATH: expected <expected>, found <found>".
  [[noreturn]] void fail(std::string_view expected, std::string_view found) const;
  /// Same, with describe() as the found part.
  [[noreturn]] void fail(std::string_view expected) const;

  // ---- mappings -------------------------------------------------------------------------------------------
  /// Requires a mapping whose keys are all in `allowed`, each given once. what_for names the mapping in the
  /// "expected" part when it is not one (e.g. "a mapping of link parameters").
  void expect_keys(std::initializer_list<std::string_view> allowed, std::string_view what_for = "a mapping") const;
  /// The member of that key, if present (call expect_keys() first).
  std::optional<Field> get(std::string_view key) const;
  /// The member of that key; refuses a missing one at this mapping's line.
  Field required(std::string_view key) const;
  /// Every member of a mapping in the file's order, as (key, value); refuses a non-mapping, a key that is
  /// not a name and a repeated key.
  std::vector<std::pair<std::string, Field>> members(std::string_view what_for = "a mapping") const;
  /// At most one of `keys` (e.g. alpha, alpha_deg); refuses two given together at the second one's line.
  /// If required, refuses none given.
  std::optional<Field> one_of(std::initializer_list<std::string_view> keys, bool required) const;

  // ---- lists ----------------------------------------------------------------------------------------------
  /// The elements of a list of min_count to max_count elements. what names an element in the message
  /// ("links" gives "expected a list of 1 to 7 links").
  std::vector<Field> elements(std::size_t min_count, std::size_t max_count, std::string_view what) const;
  /// The elements of a list of exactly count elements.
  std::vector<Field> elements(std::size_t count, std::string_view what) const;

  // ---- scalars --------------------------------------------------------------------------------------------
  /// A finite number (plain scalar: quoted strings, .nan and .inf are refused).
  double number() const;
  /// A finite number, or nullopt for an empty value / null / ~.
  std::optional<double> number_or_null() const;
  /// A finite number >= 0, or > 0 when strictly; unit (may be empty) is named in the message.
  double nonnegative(std::string_view unit = "") const;
  double positive(std::string_view unit = "") const;
  /// A finite number in [lo, hi].
  double number_in(double lo, double hi, std::string_view unit = "") const;
  /// An integer (plain scalar, no fraction).
  long long integer() const;
  /// true/false.
  bool boolean() const;
  /// Any scalar, as its text.
  std::string string() const;
  /// A scalar equal to one of choices.
  std::string choice(std::initializer_list<std::string_view> choices) const;
  std::string choice(std::span<const std::string_view> choices) const;

  // ---- fixed-length vectors -------------------------------------------------------------------------------
  /// A list of exactly n finite numbers.
  std::vector<double> numbers(std::size_t n) const;
  /// Per-element values: a list of exactly n finite numbers, or one number meaning all n are equal.
  std::vector<double> numbers_or_scalar(std::size_t n) const;
  /// A list of exactly R numbers as an Eigen vector.
  template <int R> Eigen::Matrix<double, R, 1> vec() const {
    const std::vector<double> v = numbers(R);
    Eigen::Matrix<double, R, 1> out;
    for (int i = 0; i < R; ++i) out(i) = v[static_cast<std::size_t>(i)];
    return out;
  }
  /// A list of R lists of C finite numbers (rows) as an Eigen matrix.
  template <int R, int C> Eigen::Matrix<double, R, C> matrix() const {
    Eigen::Matrix<double, R, C> out;
    read_matrix(static_cast<std::size_t>(R), static_cast<std::size_t>(C), out.data(), false);
    return out;
  }

 private:
  /// Fills out column-major (Eigen's default layout) from rows of a list of lists.
  void read_matrix(std::size_t rows, std::size_t cols, double* out, bool row_major) const;
  Field member(const YAML::Node& key, const YAML::Node& value) const;
  Field element(std::size_t index, const YAML::Node& value) const;

  YAML::Node node_;
  std::shared_ptr<const std::string> source_;
  std::string path_;
  int line_ = 0;
};

/// Shortest decimal text that reads back to exactly the same double (YAML and JSON compatible for finite v).
std::string format_number(double v);

/// A string as a YAML scalar: plain if it is a simple identifier, otherwise double-quoted and escaped.
std::string format_string(std::string_view s);

}  // namespace ismc::yaml
