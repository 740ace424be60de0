// Shock relations through simulation: a Mach 1.66 shock enters through a `shock_inflow` boundary
// (set up from a case file, as a user would) into still air at 101325 Pa, 293 K, runs down a
// 1-D tube and reflects from the wall at x_max. The simulated incident and reflected plateaus must
// match the Rankine-Hugoniot states of cfd::moving_normal_shock and cfd::reflected_shock, for the
// calorically perfect and the thermally perfect gas, and the shocks must sit where their exact
// speeds put them. A shock_inflow at x_max gives the mirror image.

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cfd/case_file.hpp"
#include "cfd/gas_case.hpp"
#include "cfd/gas_model.hpp"
#include "cfd/gas_solver.hpp"
#include "cfd/shock_relations.hpp"
#include "support/mpi_rank.hpp"

namespace {

constexpr double kAmbientPressure = 101325.0;  // Pa
constexpr double kAmbientTemperature = 293.0;  // K
constexpr double kMach = 1.66;
constexpr double kTubeLength = 1.0;  // m
constexpr int kCells = 400;

std::string tube_case(const std::string& gas_model, double mach = kMach,
                      const std::string& flux = "slau2") {
  return "[grid]\nnx = " + std::to_string(kCells) +
         "\nx_min = 0.0\nx_max = 1.0\n"
         "[gas]\nmodel = \"" +
         gas_model +
         "\"\n"
         "[numerics]\nflux = \"" +
         flux +
         "\"\nreconstruction = \"muscl\"\nlimiter = \"minmod\"\n"
         "time_integrator = \"rk3\"\ncfl = 0.5\n"
         "[boundary.x_min]\ntype = \"shock_inflow\"\nmach = " +
         std::to_string(mach) +
         "\np_ambient = 101325.0\n"
         "T_ambient = 293.0\n"
         "[boundary.x_max]\ntype = \"wall\"\n"
         "[initial]\ntype = \"uniform\"\nstate = { p = 101325.0, T = 293.0 }\n";
}

void run_to(cfd::GasSolver& solver, double t_end) {
  while (solver.time() < t_end * (1.0 - 1e-14)) {
    const double dt = std::min(solver.stable_time_step(), t_end - solver.time());
    solver.advance(dt);
  }
}

/// The centreline of the 1-D run gathered on every rank: x and the primitive fields.
struct Profile {
  std::vector<double> x, p, u, T;
};

Profile profile(const cfd::GasSolver& solver) {
  const cfd::Grid& grid = solver.grid();
  Profile all;
  for (auto* field : {&all.x, &all.p, &all.u, &all.T}) field->assign(grid.nx, 0.0);
  for (int i = 0; i < solver.slab().nx_local; ++i) {
    const int global = solver.slab().i_begin + i, c = solver.index(i, 0);
    all.x[global] = grid.x_centre(global);
    all.p[global] = solver.p()[c];
    all.u[global] = solver.u()[c];
    all.T[global] = solver.T()[c];
  }
  for (auto* field : {&all.x, &all.p, &all.u, &all.T})
    MPI_Allreduce(MPI_IN_PLACE, field->data(), grid.nx, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return all;
}

struct Plateau {
  double mean = 0.0, min = 1e300, max = -1e300;
};

Plateau plateau(const Profile& prof, const std::vector<double>& field, double x_lo, double x_hi) {
  Plateau result;
  int n = 0;
  for (size_t i = 0; i < prof.x.size(); ++i)
    if (prof.x[i] >= x_lo && prof.x[i] <= x_hi) {
      result.mean += field[i];
      result.min = std::min(result.min, field[i]);
      result.max = std::max(result.max, field[i]);
      ++n;
    }
  result.mean /= n;
  return result;
}

/// Position where p first crosses `level` coming from x_from towards x_to, interpolated linearly.
double crossing(const Profile& prof, double level, bool from_right) {
  const int n = static_cast<int>(prof.x.size());
  for (int k = 0; k + 1 < n; ++k) {
    const int a = from_right ? n - 1 - k : k, b = from_right ? a - 1 : a + 1;
    if ((prof.p[a] - level) * (prof.p[b] - level) <= 0.0)
      return prof.x[a] + (level - prof.p[a]) / (prof.p[b] - prof.p[a]) * (prof.x[b] - prof.x[a]);
  }
  return std::nan("");
}

template <class Gas>
void check_incident_and_reflected_shock(const std::string& model, const Gas& gas,
                                        double mean_tolerance, double plateau_tolerance) {
  const cfd::CaseFile file = cfd::CaseFile::from_string(tube_case(model), model + ".toml");
  const cfd::GasCase gas_case = cfd::read_gas_case(file);
  cfd::GasSolver solver(gas_case.solver, MPI_COMM_WORLD);
  solver.set_state(gas_case.initial_state);

  const cfd::NormalShock incident =
      cfd::moving_normal_shock(gas, kMach, kAmbientPressure, kAmbientTemperature);
  const cfd::NormalShock reflected = cfd::reflected_shock(gas, incident.post);
  const double dx = kTubeLength / kCells;
  const int rank = cfd_test::world_rank();

  // (a) Before the reflection: the incident shock has run 0.8 m.
  const double t_incident = 0.8 / incident.shock_speed;
  run_to(solver, t_incident);
  const Profile before = profile(solver);
  const Plateau p2 = plateau(before, before.p, 0.2, 0.7);
  const Plateau u2 = plateau(before, before.u, 0.2, 0.7);
  const Plateau T2 = plateau(before, before.T, 0.2, 0.7);
  const double x_incident = crossing(before, 0.5 * (incident.post.p + kAmbientPressure), true);
  if (rank == 0)
    std::printf(
        "%s incident: p2 = %.1f Pa (exact %.1f, plateau %.1f..%.1f), u2 = %.3f m/s (exact "
        "%.3f), T2 = %.3f K (exact %.3f), shock at %.5f m (exact %.5f)\n",
        model.c_str(), p2.mean, incident.post.p, p2.min, p2.max, u2.mean, incident.post.u, T2.mean,
        incident.post.T, x_incident, incident.shock_speed * t_incident);
  EXPECT_NEAR(p2.mean, incident.post.p, mean_tolerance * incident.post.p);
  EXPECT_NEAR(p2.min, incident.post.p, plateau_tolerance * incident.post.p);
  EXPECT_NEAR(p2.max, incident.post.p, plateau_tolerance * incident.post.p);
  EXPECT_NEAR(u2.mean, incident.post.u, mean_tolerance * incident.post.u);
  EXPECT_NEAR(T2.mean, incident.post.T, mean_tolerance * incident.post.T);
  EXPECT_NEAR(x_incident, incident.shock_speed * t_incident, 2.0 * dx);

  // (b) After the reflection: the reflected shock has run about 0.2 m back from the wall.
  const double t_wall = kTubeLength / incident.shock_speed;
  const double t_reflected = t_wall + 0.2 / std::abs(reflected.shock_speed);
  run_to(solver, t_reflected);
  const Profile after = profile(solver);
  const double x_reflected_exact = kTubeLength + reflected.shock_speed * (t_reflected - t_wall);
  const Plateau p5 = plateau(after, after.p, x_reflected_exact + 0.05, kTubeLength);
  const Plateau u5 = plateau(after, after.u, x_reflected_exact + 0.05, kTubeLength);
  const double x_reflected = crossing(after, 0.5 * (incident.post.p + reflected.post.p), true);
  if (rank == 0)
    std::printf(
        "%s reflected: p5 = %.1f Pa (exact %.1f, plateau %.1f..%.1f), |u5| <= %.3f m/s, "
        "shock at %.5f m (exact %.5f), shock speed %.2f m/s\n",
        model.c_str(), p5.mean, reflected.post.p, p5.min, p5.max,
        std::max(std::abs(u5.min), std::abs(u5.max)), x_reflected, x_reflected_exact,
        reflected.shock_speed);
  EXPECT_NEAR(p5.mean, reflected.post.p, mean_tolerance * reflected.post.p);
  EXPECT_NEAR(p5.min, reflected.post.p, plateau_tolerance * reflected.post.p);
  EXPECT_NEAR(p5.max, reflected.post.p, plateau_tolerance * reflected.post.p);
  EXPECT_LT(std::max(std::abs(u5.min), std::abs(u5.max)), 0.01 * incident.post.u);
  // The shock position is off by the start-up of the reflection, a few cells at most.
  EXPECT_NEAR(x_reflected, x_reflected_exact, 3.0 * dx);
  // The incident plateau behind the reflected shock is still there.
  const Plateau p2_after = plateau(after, after.p, 0.2, x_reflected_exact - 0.1);
  EXPECT_NEAR(p2_after.mean, incident.post.p, mean_tolerance * incident.post.p);
}

TEST(ShockTube, CaloricallyPerfectPlateausMatchRankineHugoniot) {
  const cfd::CaloricallyPerfectGas air{1.4, 287.05};
  // The design values (DESIGN.md sec. 4) of the reference solution itself.
  const cfd::NormalShock incident =
      cfd::moving_normal_shock(air, kMach, kAmbientPressure, kAmbientTemperature);
  EXPECT_NEAR(incident.post.p, 308.9e3, 0.001 * 308.9e3);
  EXPECT_NEAR(cfd::reflected_shock(air, incident.post).post.p, 798e3, 0.001 * 798e3);
  // Plateau means within 0.1 %; every cell of the plateaus within 0.5 % (the reflected plateau
  // carries the small post-reflection oscillation, about 0.15 %).
  check_incident_and_reflected_shock("calorically_perfect", air, 0.001, 0.005);
}

TEST(ShockTube, ThermallyPerfectPlateausMatchRankineHugoniot) {
  check_incident_and_reflected_shock("thermally_perfect", cfd::ThermallyPerfectAir{}, 0.001, 0.005);
}

// A Mach 3 shock entering still air: the first time step must already respect the waves of the
// inflow state (u2 + c2 = 2.5 c1), not only those of the still cells, or the inflow face runs at
// CFL 1.3 and the run turns unphysical within the first step (it did, with HLLC and Rusanov).
TEST(ShockTube, TimeStepCountsTheInflowState) {
  const cfd::CaloricallyPerfectGas air{1.4, 287.05};
  const double mach = 3.0;
  for (const std::string flux : {"slau2", "hllc", "rusanov"}) {
    const cfd::CaseFile file =
        cfd::CaseFile::from_string(tube_case("calorically_perfect", mach, flux), flux + ".toml");
    const cfd::GasCase gas_case = cfd::read_gas_case(file);
    cfd::GasSolver solver(gas_case.solver, MPI_COMM_WORLD);
    solver.set_state(gas_case.initial_state);
    const cfd::NormalShock incident =
        cfd::moving_normal_shock(air, mach, kAmbientPressure, kAmbientTemperature);
    const double dx = kTubeLength / kCells;
    const double inflow_speed = incident.post.u + air.sound_speed(incident.post.T);
    EXPECT_NEAR(solver.stable_time_step(), 0.5 * dx / inflow_speed, 1e-12 * dx / inflow_speed)
        << flux;
    const double t_end = 0.5 / incident.shock_speed;
    ASSERT_NO_THROW(run_to(solver, t_end)) << flux;
    const Profile prof = profile(solver);
    const Plateau p2 = plateau(prof, prof.p, 0.1, 0.4);
    EXPECT_NEAR(p2.mean, incident.post.p, 0.002 * incident.post.p) << flux;
    EXPECT_NEAR(crossing(prof, 0.5 * (incident.post.p + kAmbientPressure), true), 0.5, 2.0 * dx)
        << flux;
  }
}

// shock_inflow is for either x side: at x_max the post-shock gas comes in moving towards -x, and
// the run is the mirror image of one from x_min: a plateau at the Rankine-Hugoniot p2 with
// u = -u2, and the shock at x_max - W t.
TEST(ShockTube, ShockEnteringAtXMaxIsTheMirrorImage) {
  const cfd::CaloricallyPerfectGas air{1.4, 287.05};
  std::string text = tube_case("calorically_perfect");
  auto swap_section = [&](const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  swap_section("[boundary.x_min]", "[boundary.x_tmp]");
  swap_section("[boundary.x_max]", "[boundary.x_min]");
  swap_section("[boundary.x_tmp]", "[boundary.x_max]");
  const cfd::GasCase gas_case =
      cfd::read_gas_case(cfd::CaseFile::from_string(text, "leftward.toml"));
  const cfd::NormalShock incident =
      cfd::moving_normal_shock(air, kMach, kAmbientPressure, kAmbientTemperature);
  const cfd::BoundaryCondition& inflow = gas_case.solver.boundary[cfd::kXMax];
  ASSERT_EQ(inflow.type, cfd::BoundaryType::inflow);
  EXPECT_DOUBLE_EQ(inflow.state.rho, incident.post.rho);
  EXPECT_DOUBLE_EQ(inflow.state.u, -incident.post.u);
  EXPECT_DOUBLE_EQ(inflow.state.p, incident.post.p);
  EXPECT_EQ(gas_case.solver.boundary[cfd::kXMin].type, cfd::BoundaryType::wall);

  cfd::GasSolver solver(gas_case.solver, MPI_COMM_WORLD);
  solver.set_state(gas_case.initial_state);
  const double t_end = 0.5 / incident.shock_speed;  // the shock has run 0.5 m from x_max
  run_to(solver, t_end);
  const Profile prof = profile(solver);
  const Plateau p2 = plateau(prof, prof.p, 0.6, 0.9);
  const Plateau u2 = plateau(prof, prof.u, 0.6, 0.9);
  EXPECT_NEAR(p2.mean, incident.post.p, 0.001 * incident.post.p);
  EXPECT_NEAR(u2.mean, -incident.post.u, 0.001 * incident.post.u);
  const double dx = kTubeLength / kCells;
  EXPECT_NEAR(crossing(prof, 0.5 * (incident.post.p + kAmbientPressure), false), 0.5, 2.0 * dx);
}

}  // namespace
