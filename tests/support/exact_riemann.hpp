#pragma once
// Exact solution of the Riemann problem for the 1-D Euler equations of a calorically perfect gas
// (no vacuum), following the method of Toro, "Riemann Solvers and Numerical Methods for Fluid
// Dynamics", ch. 4: the star pressure is the root of the pressure function
//   f(p) = f_L(p) + f_R(p) + (u_R - u_L),
// where f_K is the shock (Rankine-Hugoniot) branch for p > p_K and the rarefaction (isentropic)
// branch otherwise; the solution is then sampled along rays x/t. Reference data for tests only.

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cfd_test {

struct PrimitiveState1D {
  double rho, u, p;
};

class ExactRiemannSolver {
 public:
  ExactRiemannSolver(PrimitiveState1D left, PrimitiveState1D right, double gamma)
      : left_(left), right_(right), gamma_(gamma) {
    if (!(gamma > 1.0)) throw std::invalid_argument("ExactRiemannSolver: gamma must be > 1");
    for (const PrimitiveState1D& s : {left, right}) {
      if (!(s.rho > 0.0) || !(s.p > 0.0) || !std::isfinite(s.u)) {
        throw std::invalid_argument("ExactRiemannSolver: need rho > 0, p > 0, finite u");
      }
    }
    c_left_ = std::sqrt(gamma * left.p / left.rho);
    c_right_ = std::sqrt(gamma * right.p / right.rho);
    // Pressure positivity condition (Toro eq. 4.40): otherwise the waves leave a vacuum between
    // them, which this solver does not handle.
    if (2.0 * (c_left_ + c_right_) / (gamma - 1.0) <= right.u - left.u) {
      throw std::domain_error("ExactRiemannSolver: the initial data generate a vacuum");
    }
    solve_star_state();
  }

  double star_pressure() const { return p_star_; }
  double star_velocity() const { return u_star_; }

  /// Similarity solution at xi = (x - x0)/t.
  PrimitiveState1D sample(double x_over_t) const {
    if (x_over_t <= u_star_) return sample_left_wave(left_, c_left_, u_star_, x_over_t);
    // The right (3-) wave is the left (1-) wave of the mirrored problem x -> -x, u -> -u.
    const PrimitiveState1D mirrored = {right_.rho, -right_.u, right_.p};
    const PrimitiveState1D s = sample_left_wave(mirrored, c_right_, -u_star_, -x_over_t);
    return {s.rho, -s.u, s.p};
  }

 private:
  struct CurveValue {
    double value, slope;  // f_K(p) and df_K/dp
  };

  // Velocity change across the wave facing state s when its pressure goes from s.p to p.
  CurveValue wave_curve(const PrimitiveState1D& s, double c, double p) const {
    const double g = gamma_;
    if (p > s.p) {  // shock: Rankine-Hugoniot
      const double a = 2.0 / ((g + 1.0) * s.rho);
      const double b = (g - 1.0) / (g + 1.0) * s.p;
      const double root = std::sqrt(a / (p + b));
      return {(p - s.p) * root, root * (1.0 - 0.5 * (p - s.p) / (p + b))};
    }
    // rarefaction: isentropic, Riemann invariant constant
    const double ratio = p / s.p;
    return {2.0 * c / (g - 1.0) * (std::pow(ratio, (g - 1.0) / (2.0 * g)) - 1.0),
            std::pow(ratio, -(g + 1.0) / (2.0 * g)) / (s.rho * c)};
  }

  void solve_star_state() {
    const double g = gamma_;
    const double z = (g - 1.0) / (2.0 * g);
    const double du = right_.u - left_.u;
    // Start from the two-rarefaction estimate: exact when both waves are rarefactions, positive
    // always, and (f being increasing and concave) never below the root, so Newton's first step
    // lands at or below the root and the iterates then increase monotonically. A step to p <= 0
    // is replaced by halving.
    double p = std::pow((c_left_ + c_right_ - 0.5 * (g - 1.0) * du) /
                            (c_left_ / std::pow(left_.p, z) + c_right_ / std::pow(right_.p, z)),
                        1.0 / z);
    for (int iteration = 0; iteration < 200; ++iteration) {
      const CurveValue f_L = wave_curve(left_, c_left_, p);
      const CurveValue f_R = wave_curve(right_, c_right_, p);
      double p_next = p - (f_L.value + f_R.value + du) / (f_L.slope + f_R.slope);
      if (p_next <= 0.0) p_next = 0.5 * p;
      const bool converged = std::fabs(p_next - p) <= 1e-15 * (p_next + p);
      p = p_next;
      if (converged) {
        p_star_ = p;
        u_star_ = 0.5 * (left_.u + right_.u) + 0.5 * (wave_curve(right_, c_right_, p).value -
                                                      wave_curve(left_, c_left_, p).value);
        return;
      }
    }
    throw std::runtime_error("ExactRiemannSolver: Newton iteration for p* did not converge");
  }

  // Solution left of the contact (xi <= u*): left state, left-facing shock or rarefaction fan,
  // left star state.
  PrimitiveState1D sample_left_wave(const PrimitiveState1D& s, double c, double u_star,
                                    double xi) const {
    const double g = gamma_;
    const double pressure_ratio = p_star_ / s.p;
    if (p_star_ > s.p) {
      const double shock_speed =
          s.u - c * std::sqrt((g + 1.0) / (2.0 * g) * pressure_ratio + (g - 1.0) / (2.0 * g));
      if (xi < shock_speed) return s;
      const double mu = (g - 1.0) / (g + 1.0);
      return {s.rho * (pressure_ratio + mu) / (mu * pressure_ratio + 1.0), u_star, p_star_};
    }
    const double head_speed = s.u - c;
    if (xi < head_speed) return s;
    const double c_star = c * std::pow(pressure_ratio, (g - 1.0) / (2.0 * g));
    const double tail_speed = u_star - c_star;
    if (xi > tail_speed) return {s.rho * std::pow(pressure_ratio, 1.0 / g), u_star, p_star_};
    // inside the fan: the ray xi is a characteristic, xi = u - c, with u + 2c/(g-1) constant
    const double c_fan = 2.0 / (g + 1.0) * (c + 0.5 * (g - 1.0) * (s.u - xi));
    const double u_fan = 2.0 / (g + 1.0) * (c + 0.5 * (g - 1.0) * s.u + xi);
    const double c_ratio = c_fan / c;
    return {s.rho * std::pow(c_ratio, 2.0 / (g - 1.0)), u_fan,
            s.p * std::pow(c_ratio, 2.0 * g / (g - 1.0))};
  }

  PrimitiveState1D left_, right_;
  double gamma_;
  double c_left_ = 0.0, c_right_ = 0.0;
  double p_star_ = 0.0, u_star_ = 0.0;
};

}  // namespace cfd_test
