#pragma once
// One-step integrators for x' = f(x) on Eigen state vectors.
#include <Eigen/Core>

namespace cosim {

/// Explicit Euler: x + h f(x). With the vehicle's f this is the paper's eq. 19-20.
template <class Vector, class Derivative>
Vector euler_step(const Vector& x, double h, Derivative&& f) {
  return x + h * f(x);
}

/// Classical fourth-order Runge-Kutta.
template <class Vector, class Derivative>
Vector rk4_step(const Vector& x, double h, Derivative&& f) {
  const Vector k1 = f(x);
  const Vector k2 = f(Vector(x + 0.5 * h * k1));
  const Vector k3 = f(Vector(x + 0.5 * h * k2));
  const Vector k4 = f(Vector(x + h * k3));
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace cosim
