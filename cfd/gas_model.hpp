#pragma once
// Thermodynamic models of air for the gas solver: a calorically perfect gas and a thermally
// perfect O2/N2 mixture. The solver is templated on the gas type, so every method is inline,
// non-virtual and allocation-free. SI units throughout: T [K], e and h [J/kg], cp, cv, R [J/kg/K].

#include <cmath>
#include <limits>

namespace cfd {

/// Molar gas constant [J/mol/K] (CODATA 2018, exact) and molar masses [kg/mol].
inline constexpr double kUniversalGasConstant = 8.314462618;
inline constexpr double kMolarMassO2 = 31.9988e-3;
inline constexpr double kMolarMassN2 = 28.0134e-3;

/// Calorically perfect gas: constant gamma and R, e = cv T (so e = 0 at 0 K).
struct CaloricallyPerfectGas {
  double gamma = 1.4, R = 287.05;

  double gas_constant() const { return R; }
  double cv(double /*T*/) const { return R / (gamma - 1.0); }
  double cp(double /*T*/) const { return gamma * R / (gamma - 1.0); }
  double gamma_at(double /*T*/) const { return gamma; }
  double internal_energy(double T) const { return cv(T) * T; }
  double enthalpy(double T) const { return cp(T) * T; }
  double sound_speed(double T) const { return std::sqrt(gamma * R * T); }
  /// Closed form; the guess is not needed.
  double temperature_from_internal_energy(double e, double /*T_guess*/) const {
    return e * (gamma - 1.0) / R;
  }
  /// The same for vectorised loops over cells (see ThermallyPerfectAir); always converged.
  double temperature_from_internal_energy_fixed_steps(double e, double T_guess,
                                                      bool& converged) const {
    converged = true;
    return temperature_from_internal_energy(e, T_guess);
  }
};

namespace detail {

/// One temperature range of a NASA 7-coefficient polynomial (McBride, Gordon & Reno, NASA
/// TM-4513, 1993): cp/R = a1 + a2 T + a3 T^2 + a4 T^3 + a5 T^4,
/// h/(RT) = a1 + a2 T/2 + a3 T^2/3 + a4 T^3/4 + a5 T^4/5 + a6/T; a7 (entropy) is kept only so the
/// table reads like the published one.
struct Nasa7 {
  double a[7];
};

// Coefficients from DESIGN.md sec. 3; low range 200-1000 K, high range 1000-6000 K.
inline constexpr Nasa7 kO2Low{{3.78245636E+00, -2.99673416E-03, 9.84730201E-06, -9.68129509E-09,
                               3.24372837E-12, -1.06394356E+03, 3.65767573E+00}};
inline constexpr Nasa7 kO2High{{3.66096065E+00, 6.56365811E-04, -1.41149627E-07, 2.05797935E-11,
                                -1.29913436E-15, -1.21597718E+03, 3.41536279E+00}};
inline constexpr Nasa7 kN2Low{{3.53100528E+00, -1.23660988E-04, -5.02999433E-07, 2.43530612E-09,
                               -1.40881235E-12, -1.04697628E+03, 2.96747038E+00}};
inline constexpr Nasa7 kN2High{{2.95257637E+00, 1.39690040E-03, -4.92631603E-07, 7.86010195E-11,
                                -4.60755204E-15, -9.23948688E+02, 5.87188762E+00}};

/// Air as O2:N2 = 1:3.76 by moles.
inline constexpr double kMoleFractionO2 = 1.0 / 4.76;
inline constexpr double kMoleFractionN2 = 3.76 / 4.76;
inline constexpr double kMolarMassAir =
    kMoleFractionO2 * kMolarMassO2 + kMoleFractionN2 * kMolarMassN2;
inline constexpr double kGasConstantAir = kUniversalGasConstant / kMolarMassAir;

/// Both species switch range at the same temperature, so the mixture is one polynomial per range.
inline constexpr double kRangeSwitchTemperature = 1000.0;

/// Mixture polynomials per unit mass, pre-scaled for Horner evaluation:
///   cv(T) = cv[0] + T (cv[1] + T (cv[2] + T (cv[3] + T cv[4])))            [J/kg/K]
///   e(T)  = e0 + T (e[0] + T (e[1] + T (e[2] + T (e[3] + T e[4]))))         [J/kg]
/// cp = cv + R and h = e + R T.
struct MixturePolynomial {
  double cv[5];
  double e[5];
  double e0;

  constexpr double cv_at(double T) const {
    return cv[0] + T * (cv[1] + T * (cv[2] + T * (cv[3] + T * cv[4])));
  }
  constexpr double e_at(double T) const {
    return e0 + T * (e[0] + T * (e[1] + T * (e[2] + T * (e[3] + T * e[4]))));
  }
};

/// Molar mixing of cp/R and h/RT is linear in the coefficients; per unit mass multiply by R_air.
/// e = h - R T removes R from the linear term.
constexpr MixturePolynomial mix_air(const Nasa7& o2, const Nasa7& n2) {
  MixturePolynomial m{};
  double a[6] = {};
  for (int k = 0; k < 6; ++k) a[k] = kMoleFractionO2 * o2.a[k] + kMoleFractionN2 * n2.a[k];
  for (int k = 0; k < 5; ++k) {
    m.cv[k] = kGasConstantAir * a[k];
    m.e[k] = kGasConstantAir * a[k] / (k + 1);
  }
  m.cv[0] -= kGasConstantAir;
  m.e[0] -= kGasConstantAir;
  m.e0 = kGasConstantAir * a[5];
  return m;
}

inline constexpr MixturePolynomial kAirLow = mix_air(kO2Low, kN2Low);

/// The published coefficients leave e(T) discontinuous at 1000 K by +6.5e-4 J/kg (7.6e-10 of
/// T in temperature, above the Newton tolerance: a target e inside that gap has no root and
/// Newton would bounce across 1000 K). Shift the high range's constant (a6) so the two ranges
/// meet exactly; the change is 2.4e-9 of a6 and keeps h(298.15 K) = 0 of the low range.
constexpr MixturePolynomial make_continuous_high_range() {
  MixturePolynomial high = mix_air(kO2High, kN2High);
  high.e0 += kAirLow.e_at(kRangeSwitchTemperature) - high.e_at(kRangeSwitchTemperature);
  return high;
}

inline constexpr MixturePolynomial kAirHigh = make_continuous_high_range();

/// c[0] + T (c[1] + T (c[2] + T (c[3] + T c[4]))) with every coefficient picked from the low or
/// the high range by a select rather than the polynomial by reference: loops over cells, faces or
/// parcels then vectorise. Same Horner order as MixturePolynomial, so the same values to the bit.
inline double horner_in_range(bool low, const double (&low_c)[5], const double (&high_c)[5],
                              double T) {
  double sum = low ? low_c[4] : high_c[4];
  for (int k = 3; k >= 0; --k) sum = (low ? low_c[k] : high_c[k]) + T * sum;
  return sum;
}
/// cv(T) and e(T) of air from the range containing T.
inline double air_cv(double T) {
  return horner_in_range(T < kRangeSwitchTemperature, kAirLow.cv, kAirHigh.cv, T);
}
inline double air_internal_energy(double T) {
  const bool low = T < kRangeSwitchTemperature;
  return (low ? kAirLow.e0 : kAirHigh.e0) + T * horner_in_range(low, kAirLow.e, kAirHigh.e, T);
}

}  // namespace detail

/// Thermally perfect air: O2:N2 = 1:3.76 molar, frozen composition, cp(T) from NASA-7
/// polynomials (McBride et al., NASA TM-4513). Enthalpy reference is NASA's: h = 0 at 298.15 K,
/// so e = h - R T is negative below 416 K. Outside 200-6000 K the nearest range's
/// polynomial is extrapolated: harmless down to 0 K, but cp peaks near 6100 K, is 11 % low by
/// 8000 K and falls below R (cv < 0) near 9950 K, so results above ~7000 K are not physical.
class ThermallyPerfectAir {
 public:
  /// The range the polynomials were fitted over (DESIGN.md sec. 3): input states must lie in it.
  static constexpr double kMinFittedTemperature = 200.0;
  static constexpr double kMaxFittedTemperature = 6000.0;

  double gas_constant() const { return detail::kGasConstantAir; }
  double cv(double T) const { return detail::air_cv(T); }
  double cp(double T) const { return cv(T) + detail::kGasConstantAir; }
  double gamma_at(double T) const { return cp(T) / cv(T); }
  double internal_energy(double T) const { return detail::air_internal_energy(T); }
  double enthalpy(double T) const { return internal_energy(T) + detail::kGasConstantAir * T; }
  /// Frozen sound speed (composition fixed, so frozen = equilibrium).
  double sound_speed(double T) const {
    return std::sqrt(gamma_at(T) * detail::kGasConstantAir * T);
  }

  /// Inverse of e(T) by Newton's method on e(T) - e = 0 with de/dT = cv, started from T_guess
  /// (the cell's previous temperature), safeguarded by bisection: e(T) increases on
  /// [0, kTemperatureOfLargestEnergy], and a step that leaves the bracket known to hold the root
  /// is replaced by its midpoint (from a cold start above ~7000 K plain Newton oscillated).
  /// Stops when the step is below 1e-10 T. A guess that is not in (0, 8000] K (including NaN) is
  /// replaced by a constant-cv estimate. Returns NaN when no temperature exists: e below e(0 K),
  /// or above the largest e the extrapolated polynomial reaches (8.7e6 J/kg).
  double temperature_from_internal_energy(double e, double T_guess) const {
    constexpr double kNoTemperature = std::numeric_limits<double>::quiet_NaN();
    if (!(e >= detail::kAirLow.e0 && e <= detail::air_internal_energy(kTemperatureOfLargestEnergy)))
      return kNoTemperature;
    double below = 0.0, above = kTemperatureOfLargestEnergy;  // e(below) <= e <= e(above)
    double T = (T_guess > 0.0 && T_guess <= kMaxTrustedGuess) ? T_guess : constant_cv_estimate(e);
    for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
      const double dT = newton_step(e, T);
      const double newton = T - dT;
      if (std::abs(dT) < kRelativeTolerance * newton) return newton;
      (dT > 0.0 ? above : below) = T;  // dT has the sign of e(T) - e (cv > 0 in the bracket)
      if (newton > below && newton < above) {
        T = newton;
      } else {
        const double midpoint = 0.5 * (below + above);
        const bool converged = std::abs(midpoint - T) < kRelativeTolerance * midpoint;
        T = midpoint;
        if (converged) return T;
      }
    }
    return kNoTemperature;
  }

  /// Branch-free variant for vectorised loops over cells: exactly three Newton steps from T_guess.
  /// From the cell's previous temperature (moved by < 1e-3 per stage except at shocks) that is
  /// round-off, by quadratic convergence; the few cells right at a strong shock iterate on.
  /// `converged` is false when the last step still moved T by more than the tolerance, or the
  /// guess or e is out of the trusted range; the caller then uses
  /// temperature_from_internal_energy (which starts over from the returned T if it is valid).
  double temperature_from_internal_energy_fixed_steps(double e, double T_guess,
                                                      bool& converged) const {
    // `&`, not `&&`: no short-circuit jumps in a vectorised loop.
    const bool trusted =
        (T_guess > 0.0) & (T_guess <= kMaxTrustedGuess) & (e >= detail::kAirLow.e0);
    // An untrusted guess is reported not converged whatever T becomes: 300 K keeps it finite.
    double T = trusted ? T_guess : 300.0;
    // Written out three times (not a loop): an inner loop would keep the cell loop scalar.
    T -= newton_step(e, T);
    T -= newton_step(e, T);
    const double dT = newton_step(e, T);
    T -= dT;
    converged = trusted & (std::abs(dT) < kRelativeTolerance * T);
    return T;
  }

 private:
  // e(T) is monotone and nearly convex: Newton takes 3 steps from a guess within 1 % and at most
  // 6 from anywhere in 200-5000 K (measured); bisection needs ~40 halvings of the bracket at
  // most, so the cap is never reached.
  static constexpr int kMaxIterations = 100;
  // Where the extrapolated high-range cv falls to zero (9972.60 K) and e(T) peaks, rounded down:
  // the upper end of the interval on which e(T) increases.
  static constexpr double kTemperatureOfLargestEnergy = 9972.0;
  static constexpr double kRelativeTolerance = 1e-10;
  // Far above 6000 K the extrapolated cv falls (negative near 9950 K): never start there.
  static constexpr double kMaxTrustedGuess = 8000.0;

  /// Newton correction for e(T) = e: (e(T) - e) / cv(T).
  static double newton_step(double e, double T) {
    return (detail::air_internal_energy(T) - e) / detail::air_cv(T);
  }

  /// Constant-cv (calorically perfect) estimate about 300 K, clamped to [50 K, the fitted range's
  /// top] so a first Newton step never starts where the polynomial is unphysical.
  static double constant_cv_estimate(double e) {
    constexpr double T_ref = 300.0;
    constexpr double e_ref = detail::kAirLow.e_at(T_ref);
    constexpr double cv_ref = detail::kAirLow.cv_at(T_ref);
    const double T = T_ref + (e - e_ref) / cv_ref;
    // Only a first guess: below the fitted range is fine as long as it stays positive.
    return T < 50.0 ? 50.0 : (T > kMaxFittedTemperature ? kMaxFittedTemperature : T);
  }
};

/// Both models are ideal gases, p = rho R T: the temperature of a state.
template <class Gas>
double temperature(const Gas& gas, double rho, double p) {
  return p / (rho * gas.gas_constant());
}

}  // namespace cfd
