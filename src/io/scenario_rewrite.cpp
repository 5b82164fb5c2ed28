// A scenario file re-written with overrides (io/scenario_rewrite.hpp).
#include "ismc/io/scenario_rewrite.hpp"

#include <filesystem>
#include <sstream>
#include <system_error>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "ismc/core/errors.hpp"
#include "ismc/io/yaml_util.hpp"
#include "ismc/model/builtin.hpp"

namespace ismc {

namespace {

/// Puts value at the dotted key of root, creating the mappings on the way.
void apply_override(YAML::Node root, const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(ErrorKind::usage, fmt::format("--set {}: expected key=value with a dotted key, found '{}'", text, text));
  const std::string key = text.substr(0, eq);
  if (text.find_first_not_of(" \t", eq + 1) == std::string::npos)
    throw InputError(ErrorKind::usage,
                     fmt::format("--set {}: expected a value after '=' (null or ~ for an empty one), found none", text));
  const YAML::Node value = yaml::parse(text.substr(eq + 1), "--set " + text).node();
  YAML::Node cur;
  cur.reset(root);
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? dot : dot - start);
    if (dot == std::string::npos) {
      cur[part] = value;
      return;
    }
    YAML::Node next = cur[part];
    if (!next.IsDefined() || next.IsNull()) {
      cur[part] = YAML::Node(YAML::NodeType::Map);
      next.reset(cur[part]);
    } else if (!next.IsMap()) {
      throw InputError(ErrorKind::usage, fmt::format("--set {}: expected {} to be a mapping in the scenario, found a "
                                                     "value that is not one",
                                                     text, key.substr(0, dot)));
    }
    cur.reset(next);
    start = dot + 1;
  }
}

}  // namespace

std::string rewrite_scenario_yaml(const std::string& path, const std::vector<std::string>& overrides,
                                  const std::string& target_dir, const std::string& comment) {
  const yaml::Field parsed = yaml::parse_file(path);
  YAML::Node root = YAML::Clone(parsed.node());
  if (!root.IsMap()) parsed.fail("a mapping of scenario sections");
  for (const std::string& o : overrides) apply_override(root, o);

  // A model file named relative to the original file is named relative to the new one.
  if (YAML::Node plant = root["plant"]; plant.IsMap()) {
    if (YAML::Node model = plant["model"]; model.IsScalar() && !builtin_model(model.Scalar())) {
      const std::filesystem::path p(model.Scalar());
      if (p.is_relative()) {
        const std::filesystem::path from = std::filesystem::absolute(std::filesystem::path(path).parent_path() / p);
        std::error_code ec;
        const std::filesystem::path rel =
            std::filesystem::relative(from, std::filesystem::absolute(target_dir.empty() ? "." : target_dir), ec);
        model = (ec || rel.empty() ? from : rel).generic_string();
      }
    }
  }

  YAML::Emitter out;
  out.SetIndent(2);
  out << root;
  if (!out.good())
    throw InputError(ErrorKind::bad_file, fmt::format("{}: cannot emit the re-written scenario: {}", path, out.GetLastError()));
  std::string text;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) text += line.empty() ? "#\n" : "# " + line + "\n";
  text += out.c_str();
  text += '\n';
  return text;
}

}  // namespace ismc
