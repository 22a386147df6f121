#pragma once
// Levenberg–Marquardt for `cosim fit`: least squares over a model that can only be run
// (each residual vector is a co-simulation), with bounds, a finite-difference Jacobian
// evaluated as one batch (the caller runs its points in parallel), and the statistics of
// the estimate: standard errors and 95 % intervals from (JᵀJ)⁻¹·σ², the correlations, and
// which parameters the data cannot tell apart. Plain C++ on Eigen's dense solvers.
#include <Eigen/Dense>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace cosim {

struct FitBounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
};

/// The residuals at each of `points`, in any order and possibly in parallel; an empty
/// optional for a point the model cannot be evaluated at (a value it refuses). Every
/// vector has the same length.
using ResidualBatch = std::function<std::vector<std::optional<Eigen::VectorXd>>(
    const std::vector<Eigen::VectorXd>& points)>;

struct LmOptions {
  int max_iterations = 100;
  double step_tolerance = 1e-8;       ///< stop when |h| <= tol * (|x| + tol)
  double cost_tolerance = 1e-12;      ///< stop when an accepted step lowers the cost less
  double gradient_tolerance = 1e-12;  ///< stop when max |Jᵀr| (scaled) is below this
  double relative_step = 1e-6;        ///< finite-difference step, relative to |x_i|
  /// JᵀJ, scaled to unit diagonal, whose condition number exceeds this is singular.
  double max_condition = 1e10;
};

struct LmResult {
  Eigen::VectorXd x;          ///< the estimate
  Eigen::VectorXd residuals;  ///< at x
  double start_cost = 0.0;    ///< ½|r|² at the start
  double cost = 0.0;          ///< ½|r|² at x
  int iterations = 0;
  int evaluations = 0;  ///< model runs, the Jacobian's included
  bool converged = false;
  std::string stop_reason;
  Eigen::MatrixXd jacobian;  ///< at x
  int dof = 0;               ///< residuals − parameters
  double sigma2 = 0.0;       ///< 2·cost / dof: the residuals' variance
  double condition = 0.0;    ///< of JᵀJ scaled to unit diagonal
  bool identifiable = true;
  /// When not identifiable: the parameters (indices) of the directions the data do not
  /// determine: those whose part of such a direction is at least a tenth of the largest.
  std::vector<int> unidentifiable;
  Eigen::VectorXd standard_errors;  ///< NaN when not identifiable
  Eigen::MatrixXd covariance;       ///< σ²(JᵀJ)⁻¹ (NaN when not identifiable)
  Eigen::MatrixXd correlation;
  double t975 = 0.0;  ///< Student's t quantile 0.975 with dof degrees of freedom
};

/// Minimises ½|r(x)|² from `start` within `bounds` (a step that leaves them is cut back to
/// them). Throws std::runtime_error when the model cannot be evaluated at the start.
LmResult levenberg_marquardt(const ResidualBatch& residuals, const Eigen::VectorXd& start,
                             const std::vector<FitBounds>& bounds, const LmOptions& options = {});

/// The `p` quantile of Student's t distribution with `dof` > 0 degrees of freedom.
double student_t_quantile(double p, int dof);

}  // namespace cosim
