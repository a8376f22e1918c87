// Basic aliases and the error type shared by every part of ocpbench.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>

namespace ocp {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
// Read-only view of a contiguous vector or vector segment (no copy when passing x.segment()).
using ConstVectorRef = Eigen::Ref<const Eigen::VectorXd>;
// Writable view of a contiguous vector.
using VectorRef = Eigen::Ref<Eigen::VectorXd>;
// Writable view of a dense matrix block (column-major, any outer stride).
using MatrixRef = Eigen::Ref<Eigen::MatrixXd>;

// Thrown when a problem description or a model is built from inconsistent input.
// field() names the offending field ("x0", "theta_bounds.lower[2]", "stages[3].cost", ...)
// so a user can find the mistake without reading ocpbench's source.
class InvalidProblemError : public std::invalid_argument {
 public:
  InvalidProblemError(std::string field, const std::string& reason)
      : std::invalid_argument(field + ": " + reason), field_(std::move(field)) {}
  // The name of the field that broke a rule.
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

}  // namespace ocp
