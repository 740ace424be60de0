// Checks of the calorically and thermally perfect air models against reference values and
// against their own thermodynamic identities.

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <utility>
#include <vector>

#include "cfd/gas_model.hpp"

namespace {

using cfd::CaloricallyPerfectGas;
using cfd::ThermallyPerfectAir;

TEST(CaloricallyPerfectGas, EnergyTemperatureRoundTrip) {
  const CaloricallyPerfectGas gas;
  for (double T = 50.0; T <= 6000.0; T += 97.0) {
    const double e = gas.internal_energy(T);
    EXPECT_NEAR(e, T * 287.05 / 0.4, 1e-9 * e);
    EXPECT_NEAR(gas.temperature_from_internal_energy(e, 1.0), T, 1e-12 * T);
  }
}

TEST(CaloricallyPerfectGas, RatioOfSpecificHeatsAndEnthalpy) {
  const CaloricallyPerfectGas gas;
  EXPECT_DOUBLE_EQ(gas.gas_constant(), 287.05);
  EXPECT_NEAR(gas.cp(300.0), 1004.675, 1e-9);  // 3.5 R
  EXPECT_NEAR(gas.cp(300.0) - gas.cv(300.0), gas.gas_constant(), 1e-10);
  EXPECT_NEAR(gas.cp(1500.0) / gas.cv(1500.0), 1.4, 1e-14);
  EXPECT_DOUBLE_EQ(gas.gamma_at(1500.0), 1.4);
  EXPECT_NEAR(gas.enthalpy(400.0) - gas.internal_energy(400.0), 287.05 * 400.0, 1e-8);
}

TEST(CaloricallyPerfectGas, SoundSpeedAt293K) {
  const CaloricallyPerfectGas gas;
  // sqrt(1.4 * 287.05 * 293) = 343.1442 m/s. DESIGN.md rounds it to 343.2, which is the value
  // at 293.15 K (343.232 m/s).
  EXPECT_NEAR(gas.sound_speed(293.0), 343.1442, 1e-4);
  EXPECT_NEAR(gas.sound_speed(293.15), 343.2, 0.05);
}

TEST(ThermallyPerfectAir, GasConstantOfTheO2N2Mixture) {
  const ThermallyPerfectAir air;
  // M = (31.9988 + 3.76 * 28.0134) / 4.76 g/mol = 28.85067 g/mol.
  EXPECT_NEAR(air.gas_constant(), 8.314462618 / 28.85067e-3, 1e-3);
  EXPECT_NEAR(air.gas_constant(), 288.19, 0.01);
}

TEST(ThermallyPerfectAir, SpecificHeatAt300K) {
  const ThermallyPerfectAir air;
  // JANAF molar cp at 300 K: O2 29.387, N2 29.125 J/mol/K; mixed 1:3.76 and divided by M this is
  // 1011.4 J/kg/K. Tabulated "air = 1005" includes 0.93 % argon, which this mixture leaves out.
  EXPECT_NEAR(air.cp(300.0), 1011.4, 1.0);
  EXPECT_NEAR(air.cp(300.0), 1005.0, 0.01 * 1005.0);
  EXPECT_NEAR(air.cp(300.0) - air.cv(300.0), air.gas_constant(), 1e-9);
}

TEST(ThermallyPerfectAir, RatioOfSpecificHeats) {
  const ThermallyPerfectAir air;
  EXPECT_NEAR(air.gamma_at(300.0), 1.40, 0.005);
  EXPECT_GT(air.gamma_at(1000.0), 1.33);
  EXPECT_LT(air.gamma_at(1000.0), 1.34);
  // Vibrational modes wake up: gamma falls monotonically with temperature in the fitted range.
  for (double T = 400.0; T <= 6000.0; T += 100.0)
    EXPECT_LT(air.gamma_at(T), air.gamma_at(T - 100.0)) << "T = " << T;
}

TEST(ThermallyPerfectAir, SoundSpeedAndEnthalpyAreConsistent) {
  const ThermallyPerfectAir air;
  for (double T : {250.0, 293.0, 800.0, 2500.0}) {
    EXPECT_NEAR(air.sound_speed(T), std::sqrt(air.gamma_at(T) * air.gas_constant() * T), 1e-12 * T);
    EXPECT_NEAR(air.enthalpy(T) - air.internal_energy(T), air.gas_constant() * T, 1e-8 * T);
  }
  // NASA reference state: elements have h = 0 at 298.15 K.
  EXPECT_NEAR(air.enthalpy(298.15), 0.0, 0.01);
}

TEST(ThermallyPerfectAir, EnthalpyIsTheIntegralOfCp) {
  const ThermallyPerfectAir air;
  // Composite Simpson rule, exact to rounding for these quartic cp(T) within one range.
  auto integral_of_cp = [&](double T_a, double T_b) {
    const int n = 200;
    const double dT = (T_b - T_a) / n;
    double sum = air.cp(T_a) + air.cp(T_b);
    for (int i = 1; i < n; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) * air.cp(T_a + i * dT);
    return sum * dT / 3.0;
  };
  for (auto [T_a, T_b] : std::vector<std::pair<double, double>>{{300.0, 900.0}, {1100.0, 5000.0}}) {
    const double dh = air.enthalpy(T_b) - air.enthalpy(T_a);
    EXPECT_NEAR(dh, integral_of_cp(T_a, T_b), 1e-9 * dh) << T_a << "-" << T_b << " K";
  }
  // Across the range switch the integral must split there.
  const double dh = air.enthalpy(1200.0) - air.enthalpy(800.0);
  EXPECT_NEAR(dh, integral_of_cp(800.0, 1000.0) + integral_of_cp(1000.0, 1200.0), 1e-9 * dh);
}

TEST(ThermallyPerfectAir, ContinuousAtTheRangeSwitch) {
  const ThermallyPerfectAir air;
  const double just_below = std::nextafter(1000.0, 0.0);
  // The published polynomials leave a 1.4e-6 J/kg/K step in cp.
  EXPECT_NEAR(air.cp(just_below), air.cp(1000.0), 1e-4);
  // e(T) is made continuous to rounding (the raw step of 6.5e-4 J/kg would fail this).
  EXPECT_NEAR(air.internal_energy(just_below), air.internal_energy(1000.0), 1e-8);
}

TEST(ThermallyPerfectAir, EnergyIncreasesWithTemperature) {
  const ThermallyPerfectAir air;
  for (double T = 10.0; T <= 6000.0; T += 10.0) {
    EXPECT_GT(air.cv(T), 0.0) << "T = " << T;
    EXPECT_GT(air.internal_energy(T), air.internal_energy(T - 10.0)) << "T = " << T;
  }
}

TEST(ThermallyPerfectAir, TemperatureFromInternalEnergyFromFarGuesses) {
  const ThermallyPerfectAir air;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> guesses = {200.0,
                                       1000.0,
                                       3000.0,
                                       5000.0,
                                       6000.0,
                                       8000.0,
                                       -5.0,
                                       0.0,
                                       1e7,
                                       nan,
                                       std::numeric_limits<double>::infinity()};
  for (double T = 200.0; T <= 5000.0; T += 13.7) {
    const double e = air.internal_energy(T);
    for (double guess : guesses)
      EXPECT_NEAR(air.temperature_from_internal_energy(e, guess), T, 1e-10 * T)
          << "T = " << T << ", guess = " << guess;
    for (double warm : {0.99 * T, 1.01 * T})
      EXPECT_NEAR(air.temperature_from_internal_energy(e, warm), T, 1e-10 * T) << "T = " << T;
  }
}

TEST(ThermallyPerfectAir, TemperatureFromInternalEnergyAtTheRangeSwitch) {
  const ThermallyPerfectAir air;
  for (double T : {1000.0 - 1e-6, 1000.0, 1000.0 + 1e-6, 999.0, 1001.0}) {
    const double e = air.internal_energy(T);
    for (double guess : {300.0, 999.9999, 1000.0, 1000.0001, 3000.0})
      EXPECT_NEAR(air.temperature_from_internal_energy(e, guess), T, 1e-10 * T)
          << "T = " << T << ", guess = " << guess;
  }
}

TEST(ThermallyPerfectAir, TemperatureFromEnergiesWithinAMillijouleOfTheRangeSwitch) {
  // The raw polynomials leave a 6.5e-4 J/kg gap in e at 1000 K: energies inside it would have no
  // root and Newton would bounce across 1000 K. Every e here must now invert to e itself.
  const ThermallyPerfectAir air;
  const double e_switch = air.internal_energy(1000.0);
  for (double de : {-5e-4, -1e-4, 1e-4, 3e-4, 6e-4, 1e-3}) {
    const double T = air.temperature_from_internal_energy(e_switch + de, 700.0);
    EXPECT_NEAR(T, 1000.0, 1e-5) << "de = " << de;
    EXPECT_NEAR(air.internal_energy(T), e_switch + de, 1e-12 * e_switch) << "de = " << de;
  }
}

// The solver's vectorised variant: three Newton steps and a flag. Warm starts (the previous
// stage's T, here within 1 %) must converge to the iterating version's T; a cold start or a
// shock-sized jump must say it has not, and bad guesses or energies must never claim it has.
TEST(ThermallyPerfectAir, FixedStepTemperatureConvergesFromWarmStartsAndFlagsTheRest) {
  const ThermallyPerfectAir air;
  for (double T = 200.0; T <= 5000.0; T += 13.7) {
    const double e = air.internal_energy(T);
    for (double warm : {0.99 * T, 0.999 * T, T, 1.001 * T, 1.01 * T}) {
      bool converged = false;
      const double T_fixed = air.temperature_from_internal_energy_fixed_steps(e, warm, converged);
      EXPECT_TRUE(converged) << "T = " << T << ", guess = " << warm;
      EXPECT_NEAR(T_fixed, air.temperature_from_internal_energy(e, warm), 1e-12 * T);
    }
  }
  const double e_hot = air.internal_energy(2500.0);
  bool converged = true;
  air.temperature_from_internal_energy_fixed_steps(e_hot, 300.0, converged);  // a strong shock
  EXPECT_FALSE(converged);
  for (double bad_guess : {0.0, -5.0, 1e7, std::numeric_limits<double>::quiet_NaN()}) {
    converged = true;
    air.temperature_from_internal_energy_fixed_steps(e_hot, bad_guess, converged);
    EXPECT_FALSE(converged) << "guess = " << bad_guess;
  }
  converged = true;
  air.temperature_from_internal_energy_fixed_steps(air.internal_energy(0.0) - 1.0, 300.0,
                                                   converged);
  EXPECT_FALSE(converged);
}

// Above the largest e the extrapolated polynomial reaches (cv < 0 beyond ≈ 9970 K) no temperature
// exists: Newton used to stop after its 20 iterations anywhere (12 689 K for e_max + 1 kJ/kg,
// with e(T) 4.9e6 J/kg off) and the cell was accepted. Up to 9000 K it still converges from any
// start; beyond e_max it must say so.
TEST(ThermallyPerfectAir, NoTemperatureAboveTheLargestEnergyOfThePolynomial) {
  const ThermallyPerfectAir air;
  double e_max = 0.0;
  for (double T = 9000.0; T <= 11000.0; T += 0.5) e_max = std::max(e_max, air.internal_energy(T));
  for (double excess : {1.0, 1e3, 1e6}) {
    for (double guess : {300.0, 5000.0, 9900.0}) {
      EXPECT_TRUE(std::isnan(air.temperature_from_internal_energy(e_max + excess, guess)))
          << "e = e_max + " << excess << ", guess = " << guess;
    }
  }
  for (double T = 200.0; T <= 9000.0; T += 97.3) {
    for (double guess : {300.0, 0.0, 7999.0}) {
      EXPECT_NEAR(air.temperature_from_internal_energy(air.internal_energy(T), guess), T, 1e-9 * T)
          << "T = " << T << ", guess = " << guess;
    }
  }
}

TEST(ThermallyPerfectAir, NoTemperatureBelowZeroKelvinEnergy) {
  const ThermallyPerfectAir air;
  const double e_at_0K = air.internal_energy(0.0);
  EXPECT_TRUE(std::isnan(air.temperature_from_internal_energy(e_at_0K - 1.0, 300.0)));
  EXPECT_TRUE(std::isnan(
      air.temperature_from_internal_energy(std::numeric_limits<double>::quiet_NaN(), 300.0)));
  EXPECT_NEAR(air.temperature_from_internal_energy(air.internal_energy(20.0), 300.0), 20.0,
              1e-10 * 20.0);
}

}  // namespace
