// Typed exceptions of the core library. Every error carries its context in the message so that
// a front end can report it once and exit.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace vtd {

/// Base class of every exception thrown by the core library.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Invalid input: configuration files, parameters or command-line values. Holds every problem
/// found, each naming the file, the key, the value and the valid range.
class ConfigError : public Error {
 public:
  explicit ConfigError(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

/// A model cannot be built from otherwise valid parameters (for example a singular matrix).
class ModelError : public Error {
 public:
  using Error::Error;
};

/// An output (CSV, bag, summary) that cannot be written while running: names the file and the
/// OS error, and says how to recover what was written (exit 4, exit_code.hpp).
class OutputError : public Error {
 public:
  using Error::Error;
};

/// A run that cannot go on with a trustworthy answer (it diverged, or the coupling iteration did
/// not converge): exit 3 whenever it happens (exit_code.hpp).
class RunFailure : public Error {
 public:
  using Error::Error;
};

/// A NaN or Inf appeared in the state, or the step became unstable: names the time, the step and
/// the quantity.
class DivergenceError : public RunFailure {
 public:
  DivergenceError(double time_s, long step, const std::string& quantity);
  /// A finite state that the step can no longer be trusted with (e.g. the step is beyond the
  /// stability limit of the contact): "unstable step at t = ... s (step n): quantity: reason".
  DivergenceError(double time_s, long step, const std::string& quantity, const std::string& reason);
  double time_s() const { return time_s_; }
  long step() const { return step_; }
  const std::string& quantity() const { return quantity_; }

 private:
  double time_s_;
  long step_;
  std::string quantity_;
};

/// Collects configuration problems so that one report lists all of them.
class ErrorCollector {
 public:
  void add(std::string problem) { problems_.push_back(std::move(problem)); }
  bool empty() const { return problems_.empty(); }
  const std::vector<std::string>& problems() const { return problems_; }
  /// Throws ConfigError with every collected problem, if there is any.
  void throwIfAny() const;

 private:
  std::vector<std::string> problems_;
};

}  // namespace vtd
