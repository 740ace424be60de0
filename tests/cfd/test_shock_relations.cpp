// Checks of the iterative Rankine-Hugoniot solver: against the closed-form ideal-gas relations,
// against the conservation laws themselves, and for the thermally perfect gas.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <stdexcept>
#include <string>

#include "cfd/gas_model.hpp"
#include "cfd/shock_relations.hpp"

namespace {

using cfd::CaloricallyPerfectGas;
using cfd::NormalShock;
using cfd::ShockState;
using cfd::ThermallyPerfectAir;

constexpr double kAmbientPressure = 101325.0;  // Pa
constexpr double kAmbientTemperature = 293.0;  // K
constexpr double kCurtainShockMach = 1.66;

/// Closed-form moving-shock relations of a calorically perfect gas (e.g. Anderson, Modern
/// Compressible Flow, ch. 7).
NormalShock ideal_gas_moving_shock(double gamma, double R, double M, double p1, double T1) {
  const double a1 = std::sqrt(gamma * R * T1);
  const double p2 = p1 * (1.0 + 2.0 * gamma / (gamma + 1.0) * (M * M - 1.0));
  const double T2 = T1 * (p2 / p1) * ((gamma - 1.0) * M * M + 2.0) / ((gamma + 1.0) * M * M);
  const double u2 = 2.0 * a1 / (gamma + 1.0) * (M - 1.0 / M);
  return {{p2 / (R * T2), u2, p2, T2}, M * a1};
}

/// Closed-form reflected shock: M_R/(M_R^2 - 1) = M_s/(M_s^2 - 1) sqrt(1 + 2(gamma - 1)/(gamma +
/// 1)^2 (M_s^2 - 1)(gamma + 1/M_s^2)), with M_R relative to the gas behind the incident shock.
NormalShock ideal_gas_reflected_shock(double gamma, double R, double Ms, double p1, double T1) {
  const NormalShock incident = ideal_gas_moving_shock(gamma, R, Ms, p1, T1);
  const double g = gamma;
  const double x = Ms / (Ms * Ms - 1.0) *
                   std::sqrt(1.0 + 2.0 * (g - 1.0) / ((g + 1.0) * (g + 1.0)) * (Ms * Ms - 1.0) *
                                       (g + 1.0 / (Ms * Ms)));
  const double MR = (1.0 + std::sqrt(1.0 + 4.0 * x * x)) / (2.0 * x);  // root of x MR^2 - MR - x
  const double p2 = incident.post.p, T2 = incident.post.T;
  const double p5 = p2 * (1.0 + 2.0 * g / (g + 1.0) * (MR * MR - 1.0));
  const double T5 = T2 * (2.0 * g * MR * MR - (g - 1.0)) * ((g - 1.0) * MR * MR + 2.0) /
                    ((g + 1.0) * (g + 1.0) * MR * MR);
  const double a2 = std::sqrt(g * R * T2);
  return {{p5 / (R * T5), 0.0, p5, T5}, -(MR * a2 - incident.post.u)};
}

void expect_relatively_near(double actual, double expected, double tolerance, const char* what) {
  EXPECT_NEAR(actual, expected, tolerance * std::abs(expected)) << what;
}

/// Mass, momentum and energy fluxes through the shock, in its own frame, and the state equation.
template <class Gas>
void expect_rankine_hugoniot(const Gas& gas, const ShockState& ahead, const NormalShock& shock,
                             double tolerance) {
  const ShockState& behind = shock.post;
  const double w_ahead = ahead.u - shock.shock_speed;
  const double w_behind = behind.u - shock.shock_speed;
  const double mass = ahead.rho * w_ahead;
  EXPECT_NEAR(behind.rho * w_behind, mass, tolerance * std::abs(mass)) << "mass";
  const double momentum = ahead.p + ahead.rho * w_ahead * w_ahead;
  EXPECT_NEAR(behind.p + behind.rho * w_behind * w_behind, momentum, tolerance * momentum)
      << "momentum";
  const double h_ahead = gas.enthalpy(ahead.T), h_behind = gas.enthalpy(behind.T);
  const double energy_scale = std::abs(h_ahead) + std::abs(h_behind) + w_ahead * w_ahead;
  EXPECT_NEAR(h_behind + 0.5 * w_behind * w_behind, h_ahead + 0.5 * w_ahead * w_ahead,
              tolerance * energy_scale)
      << "energy";
  EXPECT_NEAR(behind.p, behind.rho * gas.gas_constant() * behind.T, tolerance * behind.p)
      << "state";
}

ShockState ambient_at_rest(double R) {
  return {kAmbientPressure / (R * kAmbientTemperature), 0.0, kAmbientPressure, kAmbientTemperature};
}

TEST(ShockRelations, CurtainShockInCaloricallyPerfectAir) {
  const CaloricallyPerfectGas gas;
  const NormalShock shock =
      cfd::moving_normal_shock(gas, kCurtainShockMach, kAmbientPressure, kAmbientTemperature);
  // DESIGN.md sec. 4 check values. Its 569.8 m/s is the shock speed at 293.15 K; at 293 K it is
  // 569.62 m/s (and its u2 = 302.4 m/s is the 293 K value), hence the wider tolerance.
  EXPECT_NEAR(shock.post.p, 308.9e3, 0.05e3);
  EXPECT_NEAR(shock.post.T, 419.0, 0.5);
  EXPECT_NEAR(shock.post.u, 302.4, 0.05);
  EXPECT_NEAR(shock.shock_speed, 569.8, 0.2);
  EXPECT_NEAR(shock.shock_speed, 569.62, 0.01);

  const NormalShock exact =
      ideal_gas_moving_shock(1.4, 287.05, kCurtainShockMach, kAmbientPressure, kAmbientTemperature);
  expect_relatively_near(shock.post.rho, exact.post.rho, 1e-10, "rho2");
  expect_relatively_near(shock.post.u, exact.post.u, 1e-10, "u2");
  expect_relatively_near(shock.post.p, exact.post.p, 1e-10, "p2");
  expect_relatively_near(shock.post.T, exact.post.T, 1e-10, "T2");
  expect_relatively_near(shock.shock_speed, exact.shock_speed, 1e-10, "shock speed");
  expect_rankine_hugoniot(gas, ambient_at_rest(gas.R), shock, 1e-12);
}

TEST(ShockRelations, CurtainShockReflectedFromAWallInCaloricallyPerfectAir) {
  const CaloricallyPerfectGas gas;
  const NormalShock incident =
      cfd::moving_normal_shock(gas, kCurtainShockMach, kAmbientPressure, kAmbientTemperature);
  const NormalShock reflected = cfd::reflected_shock(gas, incident.post);
  EXPECT_NEAR(reflected.post.p, 798e3, 0.5e3);
  EXPECT_EQ(reflected.post.u, 0.0);
  EXPECT_LT(reflected.shock_speed, 0.0);

  const NormalShock exact = ideal_gas_reflected_shock(1.4, 287.05, kCurtainShockMach,
                                                      kAmbientPressure, kAmbientTemperature);
  expect_relatively_near(reflected.post.rho, exact.post.rho, 1e-10, "rho5");
  expect_relatively_near(reflected.post.p, exact.post.p, 1e-10, "p5");
  expect_relatively_near(reflected.post.T, exact.post.T, 1e-10, "T5");
  expect_relatively_near(reflected.shock_speed, exact.shock_speed, 1e-10, "reflected speed");
  expect_rankine_hugoniot(gas, incident.post, reflected, 1e-12);
}

TEST(ShockRelations, CurtainShockInThermallyPerfectAir) {
  const ThermallyPerfectAir air;
  const NormalShock incident =
      cfd::moving_normal_shock(air, kCurtainShockMach, kAmbientPressure, kAmbientTemperature);
  const NormalShock reflected = cfd::reflected_shock(air, incident.post);
  expect_rankine_hugoniot(air, ambient_at_rest(air.gas_constant()), incident, 1e-12);
  expect_rankine_hugoniot(air, incident.post, reflected, 1e-12);

  const CaloricallyPerfectGas ideal;
  const NormalShock ideal_incident =
      cfd::moving_normal_shock(ideal, kCurtainShockMach, kAmbientPressure, kAmbientTemperature);
  const NormalShock ideal_reflected = cfd::reflected_shock(ideal, ideal_incident.post);
  // Close to the ideal values but measurably different: this mixture's R is 288.19, not 287.05,
  // and its cp(293 K) is 1011 rather than 1004.7 J/kg/K. The largest gap is 0.99 % (reflected
  // shock speed), hence the 1.5 % bound.
  auto expect_close_not_equal = [](double tp, double cp, const char* what) {
    EXPECT_NEAR(tp, cp, 0.015 * std::abs(cp)) << what;
    EXPECT_GT(std::abs(tp - cp), 1e-5 * std::abs(cp)) << what;
  };
  expect_close_not_equal(incident.post.p, ideal_incident.post.p, "p2");
  expect_close_not_equal(incident.post.T, ideal_incident.post.T, "T2");
  expect_close_not_equal(incident.post.u, ideal_incident.post.u, "u2");
  expect_close_not_equal(incident.shock_speed, ideal_incident.shock_speed, "shock speed");
  expect_close_not_equal(reflected.post.p, ideal_reflected.post.p, "p5");
  expect_close_not_equal(reflected.post.T, ideal_reflected.post.T, "T5");
  expect_close_not_equal(reflected.shock_speed, ideal_reflected.shock_speed, "reflected speed");

  std::printf("thermally perfect air, Mach %.2f into %.0f Pa / %.0f K:\n", kCurtainShockMach,
              kAmbientPressure, kAmbientTemperature);
  std::printf(
      "  incident:  rho2 = %.6f kg/m3, u2 = %.4f m/s, p2 = %.2f Pa, T2 = %.4f K, W = %.4f m/s\n",
      incident.post.rho, incident.post.u, incident.post.p, incident.post.T, incident.shock_speed);
  std::printf("  reflected: rho5 = %.6f kg/m3, p5 = %.2f Pa, T5 = %.4f K, W_R = %.4f m/s\n",
              reflected.post.rho, reflected.post.p, reflected.post.T, reflected.shock_speed);
  std::printf(
      "calorically perfect: p2 = %.2f Pa, T2 = %.4f K, u2 = %.4f m/s, W = %.4f m/s,"
      " p5 = %.2f Pa, T5 = %.4f K, W_R = %.4f m/s\n",
      ideal_incident.post.p, ideal_incident.post.T, ideal_incident.post.u,
      ideal_incident.shock_speed, ideal_reflected.post.p, ideal_reflected.post.T,
      ideal_reflected.shock_speed);
}

TEST(ShockRelations, ConvergesFromWeakToStrongShocks) {
  const CaloricallyPerfectGas ideal;
  const ThermallyPerfectAir air;
  for (double M : {1.001, 1.01, 1.1, 1.5, 2.0, 3.0, 5.0, 8.0}) {
    SCOPED_TRACE(M);
    const NormalShock ideal_shock =
        cfd::moving_normal_shock(ideal, M, kAmbientPressure, kAmbientTemperature);
    const NormalShock exact =
        ideal_gas_moving_shock(1.4, 287.05, M, kAmbientPressure, kAmbientTemperature);
    expect_relatively_near(ideal_shock.post.p, exact.post.p, 1e-10, "p2");
    expect_relatively_near(ideal_shock.post.T, exact.post.T, 1e-10, "T2");

    const NormalShock shock =
        cfd::moving_normal_shock(air, M, kAmbientPressure, kAmbientTemperature);
    EXPECT_GT(shock.post.p, kAmbientPressure);
    expect_rankine_hugoniot(air, ambient_at_rest(air.gas_constant()), shock, 1e-12);
    if (M <= 4.0) {  // reflected temperature stays inside the NASA fits (T5 < 3000 K)
      const NormalShock reflected = cfd::reflected_shock(air, shock.post);
      EXPECT_GT(reflected.post.p, shock.post.p);
      expect_rankine_hugoniot(air, shock.post, reflected, 1e-12);
    }
  }
}

TEST(ShockRelations, RejectsNonPhysicalInput) {
  const CaloricallyPerfectGas gas;
  EXPECT_THROW(cfd::moving_normal_shock(gas, 1.0, kAmbientPressure, kAmbientTemperature),
               std::invalid_argument);
  EXPECT_THROW(cfd::moving_normal_shock(gas, 0.5, kAmbientPressure, kAmbientTemperature),
               std::invalid_argument);
  EXPECT_THROW(cfd::moving_normal_shock(gas, std::nan(""), kAmbientPressure, kAmbientTemperature),
               std::invalid_argument);
  EXPECT_THROW(cfd::moving_normal_shock(gas, 1.66, 0.0, kAmbientTemperature),
               std::invalid_argument);
  EXPECT_THROW(cfd::moving_normal_shock(gas, 1.66, kAmbientPressure, -1.0), std::invalid_argument);
  EXPECT_THROW(cfd::reflected_shock(gas, ShockState{1.2, 0.0, 1e5, 300.0}), std::invalid_argument);
  EXPECT_THROW(cfd::reflected_shock(gas, ShockState{1.2, -10.0, 1e5, 300.0}),
               std::invalid_argument);
  try {
    cfd::moving_normal_shock(gas, 0.9, kAmbientPressure, kAmbientTemperature);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("Mach"), std::string::npos) << error.what();
  }
}

}  // namespace
