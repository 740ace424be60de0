#include "cfd/transport.hpp"

#include <cmath>

#include "cfd/gas_model.hpp"

namespace cfd {
namespace {

/// One range of a CEA transport fit: ln X = A ln T + B/T + C/T^2 + D.
struct CeaFit {
  double A, B, C, D;
  double evaluate(double T, double log_T) const {
    return std::exp(A * log_T + (B + C / T) / T + D);
  }
};

/// Low (200-1000 K) and high (1000-5000 K) ranges of one property of one species.
struct CeaProperty {
  CeaFit low, high;
  double evaluate(double T, double log_T) const {
    return (T < 1000.0 ? low : high).evaluate(T, log_T);
  }
};

// Coefficients from DESIGN.md sec. 3 (CEA trans.inp).
constexpr CeaProperty kN2Viscosity{{0.62526577, -31.779652, -1640.7983, 1.7454992},
                                   {0.87395209, 561.52222, -173948.09, -0.39335958}};
constexpr CeaProperty kN2Conductivity{{0.85439436, 105.73224, -12347.848, 0.47793128},
                                      {0.88407146, 133.57293, -11429.64, 0.24417019}};
constexpr CeaProperty kO2Viscosity{{0.60916180, -52.244847, -599.74009, 2.0410801},
                                   {0.72216486, 175.50839, -57974.816, 1.0901044}};
constexpr CeaProperty kO2Conductivity{{0.77229167, 6.8463210, -5893.3377, 1.2210365},
                                      {0.90917351, 291.24182, -79650.171, 0.064851631}};

constexpr double kMicropoise = 1e-7;            // Pa s
constexpr double kMicrowattPerCmKelvin = 1e-4;  // W/m/K

/// Wilke's weight Phi_ij = [1 + (mu_i/mu_j)^(1/2) (M_j/M_i)^(1/4)]^2 / sqrt(8 (1 + M_i/M_j)).
/// The molar-mass factors are fixed for air, so only the viscosity ratio is computed per call.
double wilke_phi(double mu_ratio_ij, double molar_mass_i, double molar_mass_j) {
  const double s = 1.0 + std::sqrt(mu_ratio_ij) * std::sqrt(std::sqrt(molar_mass_j / molar_mass_i));
  return s * s / std::sqrt(8.0 * (1.0 + molar_mass_i / molar_mass_j));
}

}  // namespace

double n2_viscosity(double T) { return kMicropoise * kN2Viscosity.evaluate(T, std::log(T)); }
double o2_viscosity(double T) { return kMicropoise * kO2Viscosity.evaluate(T, std::log(T)); }
double n2_thermal_conductivity(double T) {
  return kMicrowattPerCmKelvin * kN2Conductivity.evaluate(T, std::log(T));
}
double o2_thermal_conductivity(double T) {
  return kMicrowattPerCmKelvin * kO2Conductivity.evaluate(T, std::log(T));
}

AirTransport air_transport(double T) {
  const double log_T = std::log(T);
  const double mu_o2 = kMicropoise * kO2Viscosity.evaluate(T, log_T);
  const double mu_n2 = kMicropoise * kN2Viscosity.evaluate(T, log_T);
  const double kappa_o2 = kMicrowattPerCmKelvin * kO2Conductivity.evaluate(T, log_T);
  const double kappa_n2 = kMicrowattPerCmKelvin * kN2Conductivity.evaluate(T, log_T);

  const double x_o2 = detail::kMoleFractionO2;
  const double x_n2 = detail::kMoleFractionN2;
  // Phi_ii = 1, so each species' denominator is x_i + x_j Phi_ij.
  const double denominator_o2 = x_o2 + x_n2 * wilke_phi(mu_o2 / mu_n2, kMolarMassO2, kMolarMassN2);
  const double denominator_n2 = x_n2 + x_o2 * wilke_phi(mu_n2 / mu_o2, kMolarMassN2, kMolarMassO2);

  return {x_o2 * mu_o2 / denominator_o2 + x_n2 * mu_n2 / denominator_n2,
          x_o2 * kappa_o2 / denominator_o2 + x_n2 * kappa_n2 / denominator_n2};
}

double air_viscosity(double T) { return air_transport(T).viscosity; }
double air_thermal_conductivity(double T) { return air_transport(T).thermal_conductivity; }

AirTransportTable::AirTransportTable() {
  const auto entries = static_cast<size_t>(kSpan) + 1;
  viscosity_.resize(entries);
  conductivity_.resize(entries);
  for (size_t k = 0; k < entries; ++k) {
    const AirTransport value = air_transport(kMinimum + static_cast<double>(k));
    viscosity_[k] = value.viscosity;
    conductivity_[k] = value.thermal_conductivity;
  }
}

}  // namespace cfd
