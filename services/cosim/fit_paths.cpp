// Parameter paths of `cosim fit`: finding a number in a scenario file and writing others
// in its place, keeping the rest of the text (comments, layout) as it is.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "cosim/fit.hpp"
#include "cosim/scenario_error.hpp"

namespace cosim {

std::string trim_fit_text(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

std::string shortest_number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::optional<double> parse_fit_number(const std::string& text) {
  const std::string t = trim_fit_text(text);
  if (t.empty()) return std::nullopt;
  double value = 0.0;
  const auto result = std::from_chars(t.data(), t.data() + t.size(), value);
  if (result.ec != std::errc() || result.ptr != t.data() + t.size()) return std::nullopt;
  return value;
}

std::vector<std::string> split_fit_text(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, separator)) out.push_back(item);
  if (!text.empty() && text.back() == separator) out.push_back("");
  return out;
}

FitSpec parse_fit_spec(const std::string& raw) {
  std::string text = trim_fit_text(raw);
  FitSpec spec;
  if (!text.empty() && text.back() == ']') {
    const auto open = text.rfind('[');
    const std::string inside =
        open == std::string::npos ? "" : text.substr(open + 1, text.size() - open - 2);
    if (inside.find(':') != std::string::npos) {
      const auto colon = inside.find(':');
      const std::string lo = trim_fit_text(inside.substr(0, colon)),
                        hi = trim_fit_text(inside.substr(colon + 1));
      if (!lo.empty()) {
        const auto v = parse_fit_number(lo);
        if (!v)
          throw std::invalid_argument("--fit " + raw + ": lower bound `" + lo +
                                      "` is not a number");
        spec.lo = *v;
      }
      if (!hi.empty()) {
        const auto v = parse_fit_number(hi);
        if (!v)
          throw std::invalid_argument("--fit " + raw + ": upper bound `" + hi +
                                      "` is not a number");
        spec.hi = *v;
      }
      if (!(spec.lo < spec.hi))
        throw std::invalid_argument("--fit " + raw + ": the lower bound must be below the upper");
      text = text.substr(0, open);
    }
  }
  const auto eq = text.find('=');
  spec.path = trim_fit_text(text.substr(0, eq));
  if (eq != std::string::npos && !trim_fit_text(text.substr(eq + 1)).empty()) {
    const auto v = parse_fit_number(text.substr(eq + 1));
    if (!v || !std::isfinite(*v))
      throw std::invalid_argument("--fit " + raw + ": start value `" +
                                  trim_fit_text(text.substr(eq + 1)) + "` is not a number");
    spec.has_start = true;
    spec.start = *v;
  }
  if (spec.path.empty()) throw std::invalid_argument("--fit " + raw + ": no parameter path");
  return spec;
}

ScenarioNumber find_scenario_number(const std::string& text, const std::string& file,
                                    const std::string& path) {
  const YAML::Node root = YAML::Load(text);
  // Segments `name` or `name[i]`.
  auto walk = [&](const std::vector<std::string>& segments) -> std::optional<YAML::Node> {
    YAML::Node node = root;
    for (const std::string& segment : segments) {
      std::string key = segment;
      std::optional<std::size_t> index;
      const auto open = segment.find('[');
      if (open != std::string::npos && segment.back() == ']') {
        key = segment.substr(0, open);
        const auto i = parse_fit_number(segment.substr(open + 1, segment.size() - open - 2));
        if (!i || *i < 0 || *i != std::floor(*i)) return std::nullopt;
        index = static_cast<std::size_t>(*i);
      }
      if (!node.IsMap()) return std::nullopt;
      const YAML::Node child = static_cast<const YAML::Node&>(node)[key];
      if (!child.IsDefined()) return std::nullopt;
      // reset(), not =: assigning a YAML::Node writes through to the node it refers to
      // (here the document's root).
      node.reset(child);
      if (index) {
        if (!node.IsSequence() || *index >= node.size()) return std::nullopt;
        node.reset(static_cast<const YAML::Node&>(node)[*index]);
      }
    }
    return node;
  };
  std::vector<std::string> segments = split_fit_text(path, '.');
  std::string found_path = path;
  std::optional<YAML::Node> node = walk(segments);
  // In the components form, NAME.KEY and components.NAME.KEY are short for
  // components.NAME.parameters.KEY.
  if (!node && segments.size() > 1 && root.IsMap() && root["components"]) {
    const std::size_t first = segments[0] == "components" && segments.size() > 2 ? 1 : 0;
    std::vector<std::string> long_form{"components", segments[first], "parameters"};
    long_form.insert(long_form.end(), segments.begin() + static_cast<std::ptrdiff_t>(first) + 1,
                     segments.end());
    node = walk(long_form);
    if (node) {
      found_path = "components." + segments[first] + ".parameters";
      for (std::size_t i = first + 1; i < segments.size(); ++i) found_path += "." + segments[i];
    }
  }
  if (!node)
    throw ScenarioError(file, path, "no such key in the scenario (write it in the file to fit it)");
  if (!node->IsScalar()) throw ScenarioError(file, path, "not a number (a map or a list)");
  const std::string scalar = node->Scalar();
  const std::optional<double> value = parse_fit_number(scalar);
  if (!value || !std::isfinite(*value))
    throw ScenarioError(file, path, "not a number, got `" + scalar + "`");
  const std::size_t pos = static_cast<std::size_t>(node->Mark().pos);
  if (text.compare(pos, scalar.size(), scalar) != 0)
    throw ScenarioError(file, path, "write it as a plain number to fit it");
  return {found_path, pos, scalar.size(), *value};
}

std::string substitute_numbers(std::string text, const std::vector<ScenarioNumber>& numbers,
                               const std::vector<double>& values) {
  std::vector<std::size_t> order(numbers.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return numbers[a].pos > numbers[b].pos; });
  for (std::size_t i : order)
    text.replace(numbers[i].pos, numbers[i].size, shortest_number(values[i]));
  return text;
}

}  // namespace cosim
