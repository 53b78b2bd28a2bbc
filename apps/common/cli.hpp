#pragma once
/// \file
/// CLI11 helpers shared by the apps' command lines: validators with readable messages, "x,y,z" number
/// lists, and parsing with the apps' exit statuses (0 after --help, 2 on any usage error).
#include <cmath>
#include <cstddef>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace perceptive::app::cli {

/// Parses `text` as one finite number (the whole string); nullopt otherwise.
inline std::optional<double> toNumber(const std::string& text) {
  if (text.empty()) return std::nullopt;
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// Parses "a,b,c" into finite numbers; nullopt if an element is not one or the count is not in
/// [min_count, max_count].
inline std::optional<std::vector<double>> toNumberList(const std::string& text, std::size_t min_count,
                                                       std::size_t max_count) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto v = toNumber(item);
    if (!v) return std::nullopt;
    out.push_back(*v);
  }
  if (text.empty() || text.back() == ',' || out.size() < min_count || out.size() > max_count) return std::nullopt;
  return out;
}

/// A finite number > 0.
inline CLI::Validator positive() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        const auto v = toNumber(s);
        return v && *v > 0.0 ? "" : "expected a number > 0, got '" + s + "'";
      },
      "> 0");
}

/// A finite number >= `min`.
inline CLI::Validator atLeast(double min) {
  return CLI::Validator(
      [min](std::string& s) -> std::string {
        const auto v = toNumber(s);
        std::ostringstream m;
        m << "expected a number >= " << min << ", got '" << s << "'";
        return v && *v >= min ? "" : m.str();
      },
      [min] {
        std::ostringstream d;
        d << ">= " << min;
        return d.str();
      }());
}

/// A comma-separated list of [min_count, max_count] finite numbers, described as `shape` ("x,y").
inline CLI::Validator numberList(std::size_t min_count, std::size_t max_count, const std::string& shape) {
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        if (toNumberList(s, min_count, max_count)) return "";
        std::ostringstream m;
        m << "expected " << shape << " (";
        if (min_count == max_count) {
          m << min_count;
        } else {
          m << min_count << " to " << max_count;
        }
        m << " comma-separated numbers), got '" << s << "'";
        return m.str();
      },
      "");
}

/// Adds option `name` taking "a,b,…" ([min_count, max_count] numbers, shown as `shape`) into `out`.
inline CLI::Option* addNumberList(CLI::App& app, const std::string& name, std::vector<double>& out,
                                  std::size_t min_count, std::size_t max_count, const std::string& shape,
                                  const std::string& description) {
  return app
      .add_option_function<std::string>(
          name, [&out, min_count, max_count](const std::string& s) { out = *toNumberList(s, min_count, max_count); },
          description)
      ->type_name(shape)
      ->check(numberList(min_count, max_count, shape));
}

/// Runs `app.parse` and then `checks` (which may throw CLI::Error for combinations of options).
/// Returns nullopt to go on, or the exit status after printing: 0 for --help, 2 for any usage error.
template <typename Checks>
std::optional<int> parse(CLI::App& app, int argc, char** argv, Checks&& checks) {
  try {
    app.parse(argc, argv);
    checks();
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return std::nullopt;
}

inline std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  return parse(app, argc, argv, [] {});
}

}  // namespace perceptive::app::cli
