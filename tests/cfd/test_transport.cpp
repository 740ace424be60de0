// Checks of the CEA + Wilke transport properties of air against reference values.

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>

#include "cfd/transport.hpp"

namespace {

/// Sutherland's law for air (mu_ref = 1.716e-5 Pa s at 273.15 K, S = 110.4 K): an independent
/// reference at moderate temperatures.
double sutherland_viscosity(double T) {
  return 1.716e-5 * std::pow(T / 273.15, 1.5) * (273.15 + 110.4) / (T + 110.4);
}

TEST(Transport, AirAt300K) {
  EXPECT_NEAR(cfd::air_viscosity(300.0), 1.85e-5, 0.005e-5);
  EXPECT_NEAR(cfd::air_viscosity(300.0), sutherland_viscosity(300.0), 0.01 * 1.846e-5);
  EXPECT_NEAR(sutherland_viscosity(300.0), 1.846e-5, 0.001e-5);
  EXPECT_NEAR(cfd::air_thermal_conductivity(300.0), 0.0263, 0.0002);
}

TEST(Transport, SpeciesAt300K) {
  // Pure-gas values at 300 K from handbooks spread by about 1 %: N2 17.9, O2 20.6-20.8 uPa s;
  // N2 25.8-26.0, O2 26.3-26.6 mW/m/K.
  EXPECT_NEAR(cfd::n2_viscosity(300.0), 17.9e-6, 0.2e-6);
  EXPECT_NEAR(cfd::o2_viscosity(300.0), 20.7e-6, 0.2e-6);
  EXPECT_NEAR(cfd::n2_thermal_conductivity(300.0), 0.0259, 0.0003);
  EXPECT_NEAR(cfd::o2_thermal_conductivity(300.0), 0.02645, 0.0003);
}

TEST(Transport, MixtureFollowsWilkesRule) {
  // mu_mix = sum_i x_i mu_i / sum_j x_j Phi_ij,
  // Phi_ij = [1 + (mu_i/mu_j)^(1/2) (M_j/M_i)^(1/4)]^2 / sqrt(8 (1 + M_i/M_j)); same Phi for kappa.
  const double x[2] = {1.0 / 4.76, 3.76 / 4.76};  // O2, N2
  const double M[2] = {31.9988e-3, 28.0134e-3};   // kg/mol
  for (double T : {220.0, 300.0, 900.0, 2500.0}) {
    const double mu[2] = {cfd::o2_viscosity(T), cfd::n2_viscosity(T)};
    const double kappa[2] = {cfd::o2_thermal_conductivity(T), cfd::n2_thermal_conductivity(T)};
    double mu_mix = 0.0, kappa_mix = 0.0;
    for (int i = 0; i < 2; ++i) {
      double denominator = 0.0;
      for (int j = 0; j < 2; ++j) {
        const double s = 1.0 + std::sqrt(mu[i] / mu[j]) * std::pow(M[j] / M[i], 0.25);
        denominator += x[j] * s * s / std::sqrt(8.0 * (1.0 + M[i] / M[j]));
      }
      mu_mix += x[i] * mu[i] / denominator;
      kappa_mix += x[i] * kappa[i] / denominator;
    }
    EXPECT_NEAR(cfd::air_viscosity(T), mu_mix, 1e-13 * mu_mix) << "T = " << T;
    EXPECT_NEAR(cfd::air_thermal_conductivity(T), kappa_mix, 1e-13 * kappa_mix) << "T = " << T;
  }
}

TEST(Transport, MixtureLiesBetweenTheSpecies) {
  for (double T = 200.0; T <= 3000.0; T += 50.0) {
    const double mu = cfd::air_viscosity(T);
    EXPECT_GT(mu, cfd::n2_viscosity(T)) << "T = " << T;
    EXPECT_LT(mu, cfd::o2_viscosity(T)) << "T = " << T;
  }
}

TEST(Transport, CombinedCallMatchesSeparateCalls) {
  for (double T : {250.0, 420.0, 1500.0}) {
    const cfd::AirTransport both = cfd::air_transport(T);
    EXPECT_DOUBLE_EQ(both.viscosity, cfd::air_viscosity(T));
    EXPECT_DOUBLE_EQ(both.thermal_conductivity, cfd::air_thermal_conductivity(T));
  }
}

TEST(Transport, PositiveAndIncreasingFrom200To3000K) {
  double previous_mu = 0.0, previous_kappa = 0.0;
  for (double T = 200.0; T <= 3000.0; T += 10.0) {
    const double mu = cfd::air_viscosity(T);
    const double kappa = cfd::air_thermal_conductivity(T);
    EXPECT_GT(mu, previous_mu) << "T = " << T;
    EXPECT_GT(kappa, previous_kappa) << "T = " << T;
    previous_mu = mu;
    previous_kappa = kappa;
  }
}

TEST(Transport, ContinuousAtTheRangeSwitch) {
  const double just_below = std::nextafter(1000.0, 0.0);
  EXPECT_NEAR(cfd::air_viscosity(just_below), cfd::air_viscosity(1000.0),
              1e-6 * cfd::air_viscosity(1000.0));
  EXPECT_NEAR(cfd::air_thermal_conductivity(just_below), cfd::air_thermal_conductivity(1000.0),
              1e-6 * cfd::air_thermal_conductivity(1000.0));
}

TEST(Transport, ViscosityAgreesWithAirTables) {
  // Sutherland's law drifts low as T rises (0.9 % below the fit at 500 K, 4 % at 1000 K), so
  // compare it only where it holds, and compare the whole range with tabulated air viscosity
  // (Incropera & DeWitt, Table A.4). Air's 0.93 % argon, missing here, would raise mu by ~0.5 %.
  for (double T = 200.0; T <= 500.0; T += 50.0)
    EXPECT_NEAR(cfd::air_viscosity(T), sutherland_viscosity(T), 0.015 * sutherland_viscosity(T))
        << "T = " << T;
  const double table[][2] = {{300.0, 184.6e-7}, {400.0, 230.1e-7}, {500.0, 270.1e-7},
                             {600.0, 305.8e-7}, {800.0, 369.8e-7}, {1000.0, 424.4e-7}};
  for (const auto& [T, mu] : table)
    EXPECT_NEAR(cfd::air_viscosity(T), mu, 0.02 * mu) << "T = " << T;
}

}  // namespace

TEST(AirTransportTable, MatchesTheFitsToTenPpm) {
  const cfd::AirTransportTable table;
  double worst = 0.0;
  for (double T = 150.0; T < 6000.0; T += 0.37) {
    const cfd::AirTransport exact = cfd::air_transport(T), tabulated = table(T);
    worst = std::max({worst, std::abs(tabulated.viscosity / exact.viscosity - 1.0),
                      std::abs(tabulated.thermal_conductivity / exact.thermal_conductivity - 1.0)});
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_GT(worst, 0.0);  // it is a table, not the fits
  // Outside the table it is the fits themselves.
  EXPECT_EQ(table(100.0).viscosity, cfd::air_transport(100.0).viscosity);
  EXPECT_EQ(table(7000.0).thermal_conductivity, cfd::air_transport(7000.0).thermal_conductivity);
}
