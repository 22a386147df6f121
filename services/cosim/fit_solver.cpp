#include "cosim/fit_solver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cosim {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

VectorXd clamp(VectorXd x, const std::vector<FitBounds>& bounds) {
  for (Index i = 0; i < x.size(); ++i)
    x[i] = std::clamp(x[i], bounds[static_cast<std::size_t>(i)].lo,
                      bounds[static_cast<std::size_t>(i)].hi);
  return x;
}

/// Forward differences (backward at an upper bound), the points run as one batch.
/// Returns false when a point cannot be evaluated.
bool jacobian(const ResidualBatch& f, const VectorXd& x, const VectorXd& r,
              const std::vector<FitBounds>& bounds, double relative_step, MatrixXd& j,
              int& evaluations) {
  const Index p = x.size();
  std::vector<VectorXd> points;
  std::vector<double> steps;
  for (Index i = 0; i < p; ++i) {
    double h = relative_step * std::max(std::abs(x[i]), 1e-3);
    if (x[i] + h > bounds[static_cast<std::size_t>(i)].hi) h = -h;
    VectorXd point = x;
    point[i] += h;
    h = point[i] - x[i];  // the step as represented
    points.push_back(point);
    steps.push_back(h);
  }
  const std::vector<std::optional<VectorXd>> values = f(points);
  evaluations += static_cast<int>(p);
  j.resize(r.size(), p);
  for (Index i = 0; i < p; ++i) {
    const std::optional<VectorXd>& v = values[static_cast<std::size_t>(i)];
    if (!v || v->size() != r.size()) return false;
    j.col(i) = (*v - r) / steps[static_cast<std::size_t>(i)];
  }
  return true;
}

/// Regularised incomplete beta I_x(a, b) by its continued fraction (modified Lentz).
double incomplete_beta(double x, double a, double b) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log1p(-x));
  if (x > (a + 1.0) / (a + b + 2.0)) return 1.0 - incomplete_beta(1.0 - x, b, a);
  const double tiny = 1e-300;
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  d = 1.0 / (std::abs(d) < tiny ? tiny : d);
  double result = d;
  for (int m = 1; m <= 300; ++m) {
    const double dm = static_cast<double>(m);
    for (int half = 0; half < 2; ++half) {
      const double numerator =
          half == 0 ? dm * (b - dm) * x / ((a + 2 * dm - 1) * (a + 2 * dm))
                    : -(a + dm) * (a + b + dm) * x / ((a + 2 * dm) * (a + 2 * dm + 1));
      d = 1.0 + numerator * d;
      d = 1.0 / (std::abs(d) < tiny ? tiny : d);
      c = 1.0 + numerator / c;
      if (std::abs(c) < tiny) c = tiny;
      result *= c * d;
      if (half == 1 && std::abs(c * d - 1.0) < 1e-15) return front * result / a;
    }
  }
  return front * result / a;
}

/// P(T <= t) for Student's t with `dof` degrees of freedom.
double student_t_cdf(double t, double dof) {
  // Near 0 through P(|T| < t), which keeps its precision there; far out through the tail.
  if (t * t < dof) {
    const double inner = 0.5 * incomplete_beta(t * t / (dof + t * t), 0.5, dof / 2.0);
    return t >= 0.0 ? 0.5 + inner : 0.5 - inner;
  }
  const double tail = 0.5 * incomplete_beta(dof / (dof + t * t), dof / 2.0, 0.5);
  return t >= 0.0 ? 1.0 - tail : tail;
}

}  // namespace

double student_t_quantile(double p, int dof) {
  if (!(p > 0.0 && p < 1.0) || dof < 1)
    throw std::invalid_argument("student_t_quantile: p in (0, 1) and dof >= 1");
  const double nu = static_cast<double>(dof);
  double lo = -1e6, hi = 1e6;
  for (int i = 0; i < 200 && hi - lo > 1e-13 * std::max(1.0, std::abs(lo)); ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_cdf(mid, nu) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

LmResult levenberg_marquardt(const ResidualBatch& f, const VectorXd& start,
                             const std::vector<FitBounds>& bounds, const LmOptions& options) {
  if (static_cast<std::size_t>(start.size()) != bounds.size())
    throw std::invalid_argument("levenberg_marquardt: one bound per parameter");
  LmResult out;
  VectorXd x = clamp(start, bounds);
  std::optional<VectorXd> first = f({x}).front();
  out.evaluations = 1;
  if (!first) throw std::runtime_error("the model cannot be evaluated at the start values");
  VectorXd r = *first;
  const Index p = x.size();
  if (r.size() <= p)
    throw std::invalid_argument("fewer residuals (" + std::to_string(r.size()) +
                                ") than parameters plus one (" + std::to_string(p + 1) + ")");
  double cost = 0.5 * r.squaredNorm();
  out.start_cost = cost;
  MatrixXd j;
  if (!jacobian(f, x, r, bounds, options.relative_step, j, out.evaluations))
    throw std::runtime_error("the model cannot be evaluated next to the start values");
  MatrixXd a = j.transpose() * j;
  VectorXd g = j.transpose() * r;
  double mu = 1e-3 * a.diagonal().maxCoeff();
  double nu = 2.0;
  out.stop_reason = "iteration limit";
  for (out.iterations = 0; out.iterations < options.max_iterations;) {
    // Scaled gradient: each parameter's by the norm of its column.
    const VectorXd scale = a.diagonal().cwiseMax(1e-300).cwiseSqrt();
    if ((g.cwiseQuotient(scale)).cwiseAbs().maxCoeff() <=
        options.gradient_tolerance * std::max(1.0, r.norm())) {
      out.converged = true;
      out.stop_reason = "gradient below tolerance";
      break;
    }
    MatrixXd damped = a;
    damped.diagonal() += mu * a.diagonal().cwiseMax(1e-300);
    VectorXd h = damped.ldlt().solve(-g);
    const VectorXd trial = clamp(x + h, bounds);
    h = trial - x;
    if (h.norm() <= options.step_tolerance * (x.norm() + options.step_tolerance)) {
      out.converged = true;
      out.stop_reason = "step below tolerance";
      break;
    }
    ++out.iterations;
    const std::optional<VectorXd> tried = f({trial}).front();
    ++out.evaluations;
    const double predicted = 0.5 * h.dot(mu * a.diagonal().cwiseMax(1e-300).cwiseProduct(h) - g);
    const double trial_cost = tried ? 0.5 * tried->squaredNorm() : 0.0;
    const double rho = tried && predicted > 0.0 ? (cost - trial_cost) / predicted : -1.0;
    if (rho > 0.0) {
      const double decrease = cost - trial_cost;
      x = trial;
      r = *tried;
      cost = trial_cost;
      if (!jacobian(f, x, r, bounds, options.relative_step, j, out.evaluations)) {
        out.stop_reason = "the model cannot be evaluated next to the estimate";
        break;
      }
      a = j.transpose() * j;
      g = j.transpose() * r;
      mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
      nu = 2.0;
      if (decrease <= options.cost_tolerance * cost) {
        out.converged = true;
        out.stop_reason = "cost change below tolerance";
        break;
      }
    } else {
      mu *= nu;
      nu *= 2.0;
      if (mu > 1e30) {
        out.stop_reason = "no step lowers the cost (damping exhausted)";
        break;
      }
    }
  }
  out.x = x;
  out.residuals = r;
  out.cost = cost;
  out.jacobian = j;
  out.dof = static_cast<int>(r.size() - p);
  out.sigma2 = 2.0 * cost / out.dof;
  out.t975 = student_t_quantile(0.975, out.dof);
  // Identifiability from JᵀJ scaled to unit diagonal.
  const VectorXd norms = a.diagonal().cwiseSqrt();
  out.standard_errors = VectorXd::Constant(p, std::numeric_limits<double>::quiet_NaN());
  out.covariance = MatrixXd::Constant(p, p, std::numeric_limits<double>::quiet_NaN());
  out.correlation = out.covariance;
  if ((norms.array() <= 0.0).any()) {
    out.identifiable = false;
    out.condition = std::numeric_limits<double>::infinity();
    for (Index i = 0; i < p; ++i)
      if (norms[i] <= 0.0) out.unidentifiable.push_back(static_cast<int>(i));
    return out;
  }
  const MatrixXd scaled = norms.cwiseInverse().asDiagonal() * a * norms.cwiseInverse().asDiagonal();
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eigen(scaled);
  const VectorXd values = eigen.eigenvalues();  // ascending
  out.condition =
      values[0] > 0.0 ? values[p - 1] / values[0] : std::numeric_limits<double>::infinity();
  if (!(out.condition <= options.max_condition)) {
    out.identifiable = false;
    for (Index k = 0; k < p; ++k) {
      if (values[k] > 0.0 && values[p - 1] / values[k] <= options.max_condition) continue;
      const double largest = eigen.eigenvectors().col(k).cwiseAbs().maxCoeff();
      for (Index i = 0; i < p; ++i) {
        const int index = static_cast<int>(i);
        if (std::abs(eigen.eigenvectors()(i, k)) >= 0.1 * largest &&
            std::find(out.unidentifiable.begin(), out.unidentifiable.end(), index) ==
                out.unidentifiable.end())
          out.unidentifiable.push_back(index);
      }
    }
    std::sort(out.unidentifiable.begin(), out.unidentifiable.end());
    return out;
  }
  out.covariance = out.sigma2 * a.inverse();
  out.standard_errors = out.covariance.diagonal().cwiseSqrt();
  out.correlation = out.standard_errors.cwiseInverse().asDiagonal() * out.covariance *
                    out.standard_errors.cwiseInverse().asDiagonal();
  return out;
}

}  // namespace cosim
