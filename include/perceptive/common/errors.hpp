#pragma once
/// \file
/// Exception types of libperceptive. Exceptions are thrown only at load and configuration time (the
/// third tier of STYLE.md); the 400 Hz path reports a status instead and never throws.
#include <stdexcept>
#include <string>

namespace perceptive {

/// A configuration file is missing, malformed, or holds a key of the wrong type, out of range, or unknown.
/// what() names the file, the key path and what was expected, e.g.
/// `config/controller.yaml: key 'impedance.kp.HFE': expected a number > 0, got -3`.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~ConfigError() override;
};

/// A robot description (URDF) is missing, malformed or does not describe the expected robot.
/// what() names the file and the problem.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~ModelError() override;
};

}  // namespace perceptive
