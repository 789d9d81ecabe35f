#pragma once
// Command-line flags for the example drivers, and a main() wrapper with consistent exit codes.
//
//   int main(int argc, char** argv) {
//     return lbdem::io::run_main([&] {
//       double re = 100;  std::string collision = "bgk";  bool vtk = false;
//       lbdem::io::CommandLine cli("cavity", "Lid-driven cavity against Ghia et al. 1982");
//       cli.option("--re", re, "Reynolds number");
//       cli.choice("--collision", collision, {"bgk", "trt", "mrt"}, "collision operator");
//       cli.option("--vtk", vtk, "write VTK output");
//       if (!cli.parse(argc, argv)) return 0;  // --help was printed
//       ...
//       return 0;
//     });
//   }
//
// A bound variable's value at registration is its default (shown by --help). Accepted forms:
// `--name value`, `--name=value`; a bool also as a bare `--name` (true), `--no-name` (false) or
// `--name=true|false|yes|no|on|off|1|0`. A number must parse as a whole token ("1e-3" yes, "12abc"
// no) and fit its type; floating-point values must be finite. Every mistake throws InputError
// that names the flag, the value and what was expected; an unknown flag suggests the closest.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <functional>
#include <initializer_list>
#include <iostream>
#include <ostream>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/io/json.hpp"

namespace lbdem::io {

/// The value types CommandLine::option can bind.
template <class T>
concept CliValue = std::same_as<T, double> || std::same_as<T, float> || std::same_as<T, int> ||
    std::same_as<T, long> || std::same_as<T, long long> || std::same_as<T, unsigned> ||
    std::same_as<T, std::size_t> || std::same_as<T, bool> || std::same_as<T, std::string>;

namespace detail {

template <class T>
constexpr const char* cli_type_name() {
  if constexpr (std::is_same_v<T, double> || std::is_same_v<T, float>)
    return "number";
  else if constexpr (std::is_same_v<T, std::size_t>)
    return "count";
  else if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>)
    return "integer";
  else if constexpr (std::is_same_v<T, bool>)
    return "bool";
  else
    return "text";
}

/// Shortest round-trip text for numbers, "true"/"false" for bools.
template <class T>
std::string cli_format(const T& v) {
  if constexpr (std::is_same_v<T, std::string>) {
    return v;
  } else if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else {
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, res.ptr);
  }
}

inline bool parse_bool(std::string_view s, bool& out) {
  std::string low(s);
  std::transform(low.begin(), low.end(), low.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (low == "true" || low == "yes" || low == "on" || low == "1") {
    out = true;
    return true;
  }
  if (low == "false" || low == "no" || low == "off" || low == "0") {
    out = false;
    return true;
  }
  return false;
}

/// Levenshtein distance, for "did you mean" suggestions.
inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

/// Parses `text` into `out`; returns an empty string on success, else what was wrong.
template <class T>
std::string cli_parse(std::string_view text, T& out) {
  if constexpr (std::is_same_v<T, std::string>) {
    out = std::string(text);
    return {};
  } else if constexpr (std::is_same_v<T, bool>) {
    return parse_bool(text, out) ? std::string() : "expected true/false, yes/no, on/off or 1/0";
  } else {
    // from_chars rejects a leading '+', which users type; accept it for numbers.
    if (text.size() > 1 && text.front() == '+') text.remove_prefix(1);
    T value{};
    const char* end = text.data() + text.size();
    const auto res = std::from_chars(text.data(), end, value);
    if (res.ec == std::errc::result_out_of_range) return "out of range for this option";
    if (res.ec != std::errc() || res.ptr != end || text.empty()) {
      if constexpr (std::is_unsigned_v<T>) {
        if (!text.empty() && text.front() == '-') return "expected a non-negative integer";
      }
      if constexpr (std::is_integral_v<T>) return "expected an integer";
      return "expected a number";
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(value)) return "expected a finite number";
    }
    out = value;
    return {};
  }
}

}  // namespace detail

class CommandLine {
 public:
  CommandLine(std::string program, std::string description)
      : program_(std::move(program)), description_(std::move(description)) {}

  /// Binds `--name` to `variable`; its current value is the default. `name` may be given with or
  /// without the leading "--".
  template <CliValue T>
  CommandLine& option(std::string_view name, T& variable, std::string help) {
    Entry e;
    e.name = normalize(name);
    e.help = std::move(help);
    e.type = detail::cli_type_name<T>();
    e.default_text = detail::cli_format(variable);
    e.is_bool = std::is_same_v<T, bool>;
    e.set = [&variable](std::string_view text) { return detail::cli_parse(text, variable); };
    e.to_json = [&variable] { return Json(variable); };
    add(std::move(e));
    return *this;
  }

  /// Binds `--name` to a string that must be one of `allowed`; the current value is the default
  /// and must itself be allowed.
  CommandLine& choice(std::string_view name, std::string& variable,
                      std::vector<std::string> allowed, std::string help) {
    Entry e;
    e.name = normalize(name);
    require(!allowed.empty(), "option '--", e.name, "' has an empty list of choices");
    require(std::find(allowed.begin(), allowed.end(), variable) != allowed.end(), "option '--",
            e.name, "': default '", variable, "' is not one of its choices ", join(allowed));
    e.help = std::move(help);
    e.type = join(allowed, "|");
    e.default_text = variable;
    e.set = [&variable, allowed](std::string_view text) -> std::string {
      if (std::find(allowed.begin(), allowed.end(), text) == allowed.end()) {
        return "expected one of " + join(allowed);
      }
      variable = std::string(text);
      return {};
    };
    e.to_json = [&variable] { return Json(variable); };
    add(std::move(e));
    return *this;
  }

  /// Parses the command line. Returns false when --help/-h was given (the help text has been
  /// printed to `out`); throws InputError on any mistake.
  bool parse(int argc, const char* const* argv, std::ostream& out = std::cout) {
    std::vector<std::string_view> args;
    for (int k = 1; k < argc; ++k) args.emplace_back(argv[k]);
    for (std::string_view a : args) {
      if (a == "--help" || a == "-h") {
        out << help();
        return false;
      }
    }
    for (std::size_t k = 0; k < args.size(); ++k) {
      std::string_view arg = args[k];
      if (arg.size() < 3 || arg.substr(0, 2) != "--") {
        throw InputError("lbdem: unexpected argument '" + std::string(arg) + "' for " + program_ +
                         " (options start with --; see --help)");
      }
      arg.remove_prefix(2);
      std::string_view name = arg, value;
      bool has_value = false;
      if (const auto eq = arg.find('='); eq != std::string_view::npos) {
        name = arg.substr(0, eq);
        value = arg.substr(eq + 1);
        has_value = true;
      }
      Entry* e = find(name);
      if (e == nullptr && !has_value && name.substr(0, 3) == "no-") {
        if (Entry* neg = find(name.substr(3)); neg != nullptr && neg->is_bool) {
          neg->set("false");
          neg->given = true;
          continue;
        }
      }
      if (e == nullptr) throw unknown(name);
      if (!has_value) {
        const bool next_is_value = k + 1 < args.size() && !looks_like_flag(args[k + 1]);
        if (e->is_bool) {
          bool dummy = false;
          if (next_is_value && detail::parse_bool(args[k + 1], dummy)) {
            value = args[++k];
          } else {
            value = "true";
          }
        } else if (next_is_value) {
          value = args[++k];
        } else {
          throw InputError("lbdem: option '--" + e->name + "' needs a value (" + e->type + ")");
        }
      }
      if (const std::string why = e->set(value); !why.empty()) {
        throw InputError("lbdem: option '--" + e->name + "': invalid value '" + std::string(value) +
                         "': " + why);
      }
      e->given = true;
    }
    return true;
  }
  bool parse(int argc, char** argv, std::ostream& out = std::cout) {
    return parse(argc, const_cast<const char* const*>(argv), out);
  }

  /// The full --help text: usage, description, every option with its type and default.
  [[nodiscard]] std::string help() const {
    std::vector<std::pair<std::string, std::string>> rows;
    for (const Entry& e : entries_) {
      std::string flag = "--" + e.name + (e.is_bool ? "" : " <" + e.type + ">");
      std::string text = e.help;
      text += " (default: " + (e.default_text.empty() ? "\"\"" : e.default_text) + ")";
      rows.emplace_back(std::move(flag), std::move(text));
    }
    rows.emplace_back("-h, --help", "print this help and exit");
    std::size_t width = 0;
    for (const auto& r : rows) width = std::max(width, r.first.size());
    std::string s = "usage: " + program_ + " [options]\n\n" + description_ + "\n\noptions:\n";
    for (const auto& [flag, text] : rows) {
      s.append("  ").append(flag).append(width - flag.size() + 2, ' ').append(text) += '\n';
    }
    s += "\nValues: --name value or --name=value; booleans also --name / --no-name.\n";
    return s;
  }

  /// Whether `--name` appeared on the command line (as opposed to keeping its default).
  [[nodiscard]] bool given(std::string_view name) const {
    const Entry* e = const_cast<CommandLine*>(this)->find(normalize(name));
    require(e != nullptr, "given(): no option '--", normalize(name), "' registered");
    return e->given;
  }

  /// Every option's current value, keyed by name without dashes: the inputs of summary.json.
  [[nodiscard]] Json to_json() const {
    Json j = Json::object();
    for (const Entry& e : entries_) j[e.name] = e.to_json();
    return j;
  }

 private:
  struct Entry {
    std::string name;  // without the leading "--"
    std::string help;
    std::string type;
    std::string default_text;
    bool is_bool = false;
    bool given = false;
    std::function<std::string(std::string_view)> set;  // "" on success, else the reason
    std::function<Json()> to_json;
  };

  static std::string normalize(std::string_view name) {
    while (!name.empty() && name.front() == '-') name.remove_prefix(1);
    return std::string(name);
  }
  static bool looks_like_flag(std::string_view a) {
    // "--x" is a flag; "-1.5" is a (negative) value.
    return a.size() >= 2 && a[0] == '-' &&
           (a[1] == '-' || std::isalpha(static_cast<unsigned char>(a[1])));
  }
  static std::string join(const std::vector<std::string>& v, const char* sep = ", ") {
    std::string s;
    for (std::size_t k = 0; k < v.size(); ++k) s += (k ? sep : "") + v[k];
    return s;
  }

  void add(Entry e) {
    require(!e.name.empty(), "option name is empty");
    require(e.name != "help" && e.name != "h", "option '--", e.name, "' is reserved");
    require(find(e.name) == nullptr, "option '--", e.name, "' is registered twice");
    entries_.push_back(std::move(e));
  }
  Entry* find(std::string_view name) {
    for (Entry& e : entries_) {
      if (e.name == name) return &e;
    }
    return nullptr;
  }
  InputError unknown(std::string_view name) const {
    std::string msg = "lbdem: unknown option '--" + std::string(name) + "' for " + program_;
    const Entry* best = nullptr;
    std::size_t best_d = 0;
    for (const Entry& e : entries_) {
      const std::size_t d = detail::edit_distance(name, e.name);
      if (best == nullptr || d < best_d) {
        best = &e;
        best_d = d;
      }
    }
    // Suggest only plausible typos: up to a third of the name's length, at least 2 edits.
    if (best != nullptr && best_d <= std::max<std::size_t>(2, best->name.size() / 3)) {
      msg += "; did you mean '--" + best->name + "'?";
    }
    return InputError(msg + " (see --help)");
  }

  std::string program_;
  std::string description_;
  std::vector<Entry> entries_;
};

/// Exit codes of run_main: 0 success, 1 unexpected error, 2 bad input, 3 unstable run.
enum ExitCode : int { exit_ok = 0, exit_error = 1, exit_input_error = 2, exit_stability_error = 3 };

/// Runs a driver's body and turns exceptions into `error: ...` on stderr and an exit code:
/// InputError -> 2, StabilityError -> 3, any other exception -> 1. The body may return an int
/// (the exit code) or void (0).
template <class F>
int run_main(F&& body, std::ostream& err = std::cerr) {
  auto text = [](const char* what) {
    std::string_view s(what);
    if (s.substr(0, 7) == "lbdem: ") s.remove_prefix(7);  // "error: lbdem: ..." reads badly
    return std::string(s);
  };
  try {
    if constexpr (std::is_void_v<std::invoke_result_t<F&>>) {
      std::forward<F>(body)();
      return exit_ok;
    } else {
      return static_cast<int>(std::forward<F>(body)());
    }
  } catch (const InputError& e) {
    err << "error: " << text(e.what()) << '\n';
    return exit_input_error;
  } catch (const StabilityError& e) {
    err << "error: " << text(e.what()) << '\n';
    return exit_stability_error;
  } catch (const std::exception& e) {
    err << "error: " << text(e.what()) << '\n';
    return exit_error;
  } catch (...) {
    err << "error: unknown exception\n";
    return exit_error;
  }
}

}  // namespace lbdem::io
