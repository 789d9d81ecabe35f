#pragma once
// Errors and warnings. Bad input throws InputError naming the value and the allowed range; a run
// that goes wrong throws StabilityError with the step, the place and the cause. Warnings go to a
// replaceable sink so that tests and drivers can capture them.
#include <cstdio>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace lbdem {

/// Invalid configuration or input (negative radius, tau <= 1/2, ...). Thrown before a run starts.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A run became unstable or left its valid range. Carries where and when.
class StabilityError : public std::runtime_error {
 public:
  StabilityError(long long step, std::string place, std::string cause)
      : std::runtime_error(compose(step, place, cause)),
        step_(step),
        place_(std::move(place)),
        cause_(std::move(cause)) {}
  [[nodiscard]] long long step() const noexcept { return step_; }
  [[nodiscard]] const std::string& place() const noexcept { return place_; }
  [[nodiscard]] const std::string& cause() const noexcept { return cause_; }

 private:
  static std::string compose(long long step, const std::string& place, const std::string& cause) {
    std::ostringstream os;
    os << "lbdem: run stopped at step " << step << ", " << place << ": " << cause;
    return os.str();
  }
  long long step_;
  std::string place_;
  std::string cause_;
};

/// Warning sink: by default prints to stderr; replace it to collect or silence warnings.
using WarningHandler = std::function<void(const std::string&)>;

namespace detail {
inline WarningHandler& warning_handler() {
  static WarningHandler handler = [](const std::string& msg) {
    std::fputs(("lbdem warning: " + msg + "\n").c_str(), stderr);
  };
  return handler;
}
}  // namespace detail

/// Installs a new warning handler and returns the previous one.
inline WarningHandler set_warning_handler(WarningHandler h) {
  return std::exchange(detail::warning_handler(), std::move(h));
}

inline void warn(const std::string& msg) { detail::warning_handler()(msg); }

/// Builds a message from streamable parts: lbdem::message("tau = ", tau, " must be > 1/2").
template <class... Parts>
std::string message(const Parts&... parts) {
  std::ostringstream os;
  os.precision(10);
  (os << ... << parts);
  return os.str();
}

/// Throws InputError with the streamed message unless cond holds.
template <class... Parts>
void require(bool cond, const Parts&... parts) {
  if (!cond) throw InputError("lbdem: " + message(parts...));
}

}  // namespace lbdem
