// The gas–parcel fixes inside Debian's LIGGGHTS, driven in-process through lammps.h/input.h.
//
// Run plain (1 rank) by ctest for every test but TwoRanks.*, and under `mpirun -np 2` for
// TwoRanks.*, which repeat scenarios on 2 ranks and compare them with a 1-rank run.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

// clang-format off
#include "atom.h"
#include "input.h"
#include "lammps.h"
#include "library.h"
#include "modify.h"
#include "update.h"
// clang-format on

#include "liggghts_fixes/fix_gas_drag.h"
#include "liggghts_fixes/fix_gas_exchange.h"
#include "liggghts_fixes/fix_gas_field.h"
#include "liggghts_fixes/fix_gas_heat_gunn.h"
#include "liggghts_fixes/models/drag_models.h"
#include "liggghts_fixes/models/heat_models.h"
#include "liggghts_fixes/models/prescribed_gas_field.h"
#include "liggghts_fixes/models/tabulated_models.h"
#include "liggghts_fixes/register_fixes.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

// Table 1 of the paper.
constexpr double kRhoP = 2460.0, kCpP = 840.0, kRadius = 0.45e-3;
constexpr double kKn = 1.0e5, kKt = 1.0e4, kEtaN = 4.34e-2, kEtaT = 1.46e-2, kFriction = 0.6;
const double kSphereMass = kRhoP * 4.0 / 3.0 * kPi * kRadius * kRadius * kRadius;

// One LIGGGHTS instance with our fix styles, silent.
class Dem {
 public:
  explicit Dem(MPI_Comm comm) {
    // CFDDEM_TEST_VERBOSE=1 keeps LIGGGHTS' screen output (and its error messages) visible.
    // Silent is /dev/null, not `none`: LIGGGHTS' insertion regions write to the screen without
    // checking for it (Region::reset_random).
    const bool verbose = std::getenv("CFDDEM_TEST_VERBOSE") != nullptr;
    const char* args[] = {"liggghts", "-log",     "none", "-echo", verbose ? "screen" : "none",
                          "-screen",  "/dev/null"};
    lmp_ = std::make_unique<LAMMPS_NS::LAMMPS>(verbose ? 5 : 7, const_cast<char**>(args), comm);
    register_cfddem_fix_styles(lmp_.get());
  }
  void cmd(const std::string& line) { lmp_->input->one(line.c_str()); }
  void cmds(const std::vector<std::string>& lines) {
    for (const auto& l : lines) cmd(l);
  }
  LAMMPS_NS::LAMMPS* lmp() const { return lmp_.get(); }

  // Values of every atom by tag, on every rank: row(i, out) fills `ncols` values of local atom i.
  std::vector<double> by_tag(int ncols, const std::function<void(int, double*)>& row) const {
    const auto natoms = static_cast<int>(lmp_->atom->natoms);
    std::vector<double> local(static_cast<std::size_t>(natoms * ncols), 0.0), all(local.size());
    for (int i = 0; i < lmp_->atom->nlocal; ++i) {
      row(i, &local[static_cast<std::size_t>((lmp_->atom->tag[i] - 1) * ncols)]);
    }
    MPI_Allreduce(local.data(), all.data(), natoms * ncols, MPI_DOUBLE, MPI_SUM, lmp_->world);
    return all;
  }
  std::vector<double> velocities() const {
    return by_tag(3, [this](int i, double* r) {
      for (int k = 0; k < 3; ++k) r[k] = lmp_->atom->v[i][k];
    });
  }
  std::vector<double> positions() const {
    return by_tag(3, [this](int i, double* r) {
      for (int k = 0; k < 3; ++k) r[k] = lmp_->atom->x[i][k];
    });
  }
  // Per-atom output column `col` (0-based) of a gas exchange fix.
  std::vector<double> fix_column(const char* fix_id, int col) const {
    auto* fix = cfddem::FixGasExchange::find(lmp_.get(), fix_id);
    return by_tag(1, [fix, col](int i, double* r) { *r = fix->array_atom[i][col]; });
  }
  std::vector<double> exchange_column(const char* fix_id, int col) const {
    auto* fix = cfddem::FixGasExchange::find(lmp_.get(), fix_id);
    return by_tag(1, [fix, col](int i, double* r) { *r = fix->exchange(i, col); });
  }
  std::vector<double> temperatures(const char* heat_id) const {
    auto* fix =
        dynamic_cast<cfddem::FixGasHeatGunn*>(cfddem::FixGasExchange::find(lmp_.get(), heat_id));
    return by_tag(1, [fix](int i, double* r) { *r = fix->temperature()[i]; });
  }

 private:
  std::unique_ptr<LAMMPS_NS::LAMMPS> lmp_;
};

std::string g17(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// A periodic box with Table 1's linear spring–dashpot contacts; atoms are added by the caller.
std::vector<std::string> preamble(int dimension, double half_box, double dt) {
  const std::string b = g17(half_box);
  const std::string zlo = dimension == 2 ? "-0.001" : "-" + b;
  const std::string zhi = dimension == 2 ? "0.001" : b;
  return {"units si",
          "atom_style granular",
          "atom_modify map array",
          "boundary p p p",
          "newton off",
          "communicate single vel yes",
          "dimension " + std::to_string(dimension),
          "region box block -" + b + " " + b + " -" + b + " " + b + " " + zlo + " " + zhi +
              " units box",
          "create_box 1 box",
          "neighbor 0.0002 bin",
          "neigh_modify delay 0",
          "fix m1 all property/global kn peratomtypepair 1 " + g17(kKn),
          "fix m2 all property/global kt peratomtypepair 1 " + g17(kKt),
          "fix m3 all property/global gamman_abs peratomtypepair 1 " + g17(kEtaN),
          "fix m4 all property/global gammat_abs peratomtypepair 1 " + g17(kEtaT),
          "fix m5 all property/global coefficientFriction peratomtypepair 1 " + g17(kFriction),
          "pair_style gran model hooke/stiffness tangential history absolute_damping on",
          "pair_coeff * *",
          "timestep " + g17(dt)};
}

// A parcel of Table 1's glass: diameter, density and — for 2-D runs, where LIGGGHTS would use the
// disc mass — the real sphere mass.
std::vector<std::string> parcel(int tag, double x, double y, double z, double vx, double vy) {
  const std::string t = std::to_string(tag);
  return {"create_atoms 1 single " + g17(x) + " " + g17(y) + " " + g17(z) + " units box",
          "set atom " + t + " diameter " + g17(2 * kRadius) + " density " + g17(kRhoP),
          "set atom " + t + " mass " + g17(kSphereMass),
          "set atom " + t + " vx " + g17(vx) + " vy " + g17(vy)};
}

// The 3-D box of preamble() with parcel 1 at rest at the origin.
void add_one_parcel_at_rest(Dem& dem, double dt) {
  dem.cmds(preamble(3, 0.05, dt));
  for (const auto& l : parcel(1, 0.0, 0.0, 0.0, 0.0, 0.0)) dem.cmd(l);
}

// The 3-D box of preamble() with parcels 1 and 2 at rest at y = 0.01 and y = -0.02.
void add_two_parcels_at_rest(Dem& dem) {
  dem.cmds(preamble(3, 0.05, 1e-7));
  for (const auto& l : parcel(1, 0.0, 0.01, 0.0, 0.0, 0.0)) dem.cmd(l);
  for (const auto& l : parcel(2, 0.0, -0.02, 0.0, 0.0, 0.0)) dem.cmd(l);
}

// Post-shock state of a Mach 1.66 shock into 101325 Pa / 293 K air (DESIGN.md §4).
const char* kPostShock = "fix gas all gas/field/prescribed u 302.4 0 0 p 308900 T 419";

// The gas a gas/field/prescribed field gives at its reference point.
cfddem::GasAtPoint prescribed_state(const cfddem::GasField* field) {
  return dynamic_cast<const cfddem::models::PrescribedGasField&>(*field).state_at_reference();
}

// The gas of the prescribed field fix `gas` at its reference point.
cfddem::GasAtPoint prescribed_gas(Dem& dem) {
  return prescribed_state(cfddem::FixGasField::find(dem.lmp(), "gas")->field());
}

}  // namespace

// ---- integer sizes / layout agree with the packaged library ---------------------------------

TEST(LiggghtsAbi, IntegerSizesAndLayoutMatchLibrary) {
  Dem dem(MPI_COMM_WORLD);
  dem.cmds(preamble(3, 0.01, 1e-7));
  for (const auto& l : parcel(1, 0.0, 0.0, 0.0, 0.0, 0.0)) dem.cmd(l);
  for (const auto& l : parcel(2, 0.005, 0.0, 0.0, 0.0, 0.0)) dem.cmd(l);
  dem.cmds({kPostShock, "fix drag all gas/drag gas", "fix integr all nve/sphere", "run 7"});
  LAMMPS_NS::LAMMPS* lmp = dem.lmp();
  // bigint read through our headers equals what the library reports through its C interface.
  EXPECT_EQ(lmp->update->ntimestep, 7);
  EXPECT_EQ(lmp->atom->natoms, 2);
  auto* natoms_c =
      static_cast<LAMMPS_NS::bigint*>(lammps_extract_global(lmp, const_cast<char*>("natoms")));
  ASSERT_NE(natoms_c, nullptr);
  EXPECT_EQ(*natoms_c, 2);
  EXPECT_EQ(lammps_extract_atom(lmp, const_cast<char*>("x")), static_cast<void*>(lmp->atom->x));
  EXPECT_EQ(lammps_extract_atom(lmp, const_cast<char*>("rmass")),
            static_cast<void*>(lmp->atom->rmass));
  auto* drag = cfddem::FixGasExchange::find(lmp, "drag");
  ASSERT_NE(drag, nullptr);
  EXPECT_STREQ(drag->style, "gas/drag");
  EXPECT_STREQ(drag->id, "drag");
  EXPECT_EQ(lmp->modify->fix[lmp->modify->find_fix("drag")], drag);
  EXPECT_EQ(drag->steps_accumulated(), 7);
  EXPECT_DOUBLE_EQ(lmp->atom->rmass[0], kSphereMass);
}

// ---- single parcel vs an independent ODE integration ----------------------------------------

namespace {

struct OdeState {
  double v[3];
  double T;
};

// Ling drag with Ψ (cap 0.3), as the fixes use it, on a test parcel with velocity v_p in gas g.
cfddem::models::DragResult ling_drag(const cfddem::GasAtPoint& g, const double v_p[3]) {
  cfddem::models::DragInput in;
  in.rho_g = g.rho;
  in.mu_g = g.mu;
  in.sound_speed = g.sound_speed;
  in.alpha_g = g.alpha_g;
  in.diameter = 2.0 * kRadius;
  for (int k = 0; k < 3; ++k) in.u_rel[k] = g.u[k] - v_p[k];
  return cfddem::models::drag_force(cfddem::models::DragLaw::ling, in, 0.3);
}

// The same laws as the fixes: Ling drag with Ψ, -V∇p, Gunn heat with Pr = 0.7.
OdeState ode_rhs(const OdeState& s, const cfddem::GasAtPoint& g) {
  const double d = 2.0 * kRadius, V = 4.0 / 3.0 * kPi * kRadius * kRadius * kRadius;
  const auto drag = ling_drag(g, s.v);
  OdeState r{};
  for (int k = 0; k < 3; ++k) r.v[k] = (drag.force[k] - V * g.grad_p[k]) / kSphereMass;
  const double Nu = cfddem::models::gunn_nusselt(g.alpha_g, drag.Re, 0.7);
  r.T = cfddem::models::convective_heat_rate(Nu, g.kappa, d, g.T, s.T) / (kSphereMass * kCpP);
  return r;
}

// K = |F|/|u_g - u_p| of a parcel at rest in the gas g.
double drag_coefficient_at_rest(const cfddem::GasAtPoint& g) {
  const double at_rest[3] = {0.0, 0.0, 0.0};
  const auto drag = ling_drag(g, at_rest);
  return std::hypot(drag.force[0], drag.force[1], drag.force[2]) /
         std::hypot(g.u[0], g.u[1], g.u[2]);
}

OdeState rk4_step(const OdeState& s, const cfddem::GasAtPoint& g, double h) {
  auto add = [](const OdeState& a, const OdeState& b, double c) {
    OdeState o{};
    for (int k = 0; k < 3; ++k) o.v[k] = a.v[k] + c * b.v[k];
    o.T = a.T + c * b.T;
    return o;
  };
  const OdeState k1 = ode_rhs(s, g), k2 = ode_rhs(add(s, k1, h / 2), g),
                 k3 = ode_rhs(add(s, k2, h / 2), g), k4 = ode_rhs(add(s, k3, h), g);
  OdeState o{};
  for (int k = 0; k < 3; ++k)
    o.v[k] = s.v[k] + h / 6 * (k1.v[k] + 2 * k2.v[k] + 2 * k3.v[k] + k4.v[k]);
  o.T = s.T + h / 6 * (k1.T + 2 * k2.T + 2 * k3.T + k4.T);
  return o;
}

}  // namespace

// Tolerance: nve/sphere is velocity Verlet, but a velocity-dependent force is evaluated at the
// half-step velocity, so the half-step velocities follow forward Euler and the scheme is first
// order: the error in v stays below (dt/2)·|a_0|·max(t/τ e^(-t/τ)) <= (dt/2)|a_0|/e (τ = drag
// relaxation time m_p/K_0), about 8e-4 m/s here; we allow dt·|a_0|/2 (≈ 2e-3 m/s of ~70 m/s),
// and the same for T with |dT/dt|_0. RK4 at h = 1e-6 s (h/τ ≈ 1e-4) is exact to ~1e-13 by
// comparison. With `every N` the coefficients K and G are frozen for N steps at the velocity
// predicted for the middle of them, a second-order error: we allow dt·|a_0|·N² dt/τ on top.
// Frozen at the refresh's velocity instead (first order), the error at N = 10 is 4.1e-3 m/s
// and at N = 100 3.8e-2 m/s, which fail these bounds.
// How the single parcel's coefficients are refreshed: `every N`, or (gas_step > 0) as in a
// coupled run, from a gas/field/external that is updated before each run of gas_step DEM steps,
// the fixes with `every N on_update yes` (N larger than gas_step, so the updates decide).
struct RefreshCase {
  int every;
  int gas_step;
};
void PrintTo(const RefreshCase& c, std::ostream* os) {
  *os << "every " << c.every;
  if (c.gas_step > 0) *os << " on_update yes, gas step " << c.gas_step;
}

class SingleParcel : public ::testing::TestWithParam<RefreshCase> {};

TEST_P(SingleParcel, VelocityAndTemperatureMatchOdeReference) {
  const RefreshCase refresh = GetParam();
  const int interval = refresh.gas_step > 0 ? refresh.gas_step : refresh.every;
  std::string refresh_kw = " every " + std::to_string(refresh.every);
  if (refresh.gas_step > 0) refresh_kw += " on_update yes";
  const double dt = 1e-7;
  Dem dem(MPI_COMM_WORLD);
  dem.cmds(preamble(3, 0.05, dt));
  for (const auto& l : parcel(1, -0.04, 0.0, 0.0, 0.0, 0.0)) dem.cmd(l);
  const std::string prescribed =
      "gas/field/prescribed u 302.4 0 0 p 308900 T 419 grad_p -1e5 2e4 0";
  if (refresh.gas_step > 0) {
    dem.cmds(
        {"fix reference all " + prescribed, "fix gas all gas/field/external sample on_update"});
  } else {
    dem.cmd("fix gas all " + prescribed);
  }
  dem.cmds({"fix drag all gas/drag gas law ling phi_cap 0.3" + refresh_kw,
            "fix pg all gas/pressure_gradient gas" + refresh_kw,
            "fix heat all gas/heat/gunn gas cp 840 T0 293 prandtl 0.7" + refresh_kw,
            "fix integr all nve/sphere"});
  const cfddem::GasField* field =
      cfddem::FixGasField::find(dem.lmp(), refresh.gas_step > 0 ? "reference" : "gas")->field();
  cfddem::FixGasField* gas = cfddem::FixGasField::find(dem.lmp(), "gas");
  if (refresh.gas_step > 0) gas->attach(field);
  const cfddem::GasAtPoint g = prescribed_state(field);

  OdeState s{{0.0, 0.0, 0.0}, 293.0};
  const OdeState a0 = ode_rhs(s, g);
  const double tau = kSphereMass / drag_coefficient_at_rest(g);
  const double allowance = 0.5 + interval * interval * dt / tau;
  const double tol_v = allowance * dt * std::sqrt(a0.v[0] * a0.v[0] + a0.v[1] * a0.v[1]);
  const double tol_T = allowance * dt * std::fabs(a0.T);
  double worst_v = 0.0, worst_T = 0.0;
  const int chunks = 20, steps_per_chunk = 1000;
  const double h = 1e-6;
  const int rk_per_chunk = static_cast<int>(std::lround(steps_per_chunk * dt / h));
  if (refresh.gas_step > 0) dem.cmd("run 0");
  for (int c = 1; c <= chunks; ++c) {
    if (refresh.gas_step > 0) {
      for (int n = 0; n < steps_per_chunk; n += refresh.gas_step) {
        gas->gas_updated();  // what the coupling does before each sub-cycle
        dem.cmd("run " + std::to_string(refresh.gas_step) + " pre no post no");
      }
    } else {
      dem.cmd("run " + std::to_string(steps_per_chunk));
    }
    for (int n = 0; n < rk_per_chunk; ++n) s = rk4_step(s, g, h);
    const auto v = dem.velocities();
    const auto T = dem.temperatures("heat");
    EXPECT_NEAR(v[0], s.v[0], tol_v) << "t = " << c * steps_per_chunk * dt;
    EXPECT_NEAR(v[1], s.v[1], tol_v) << "t = " << c * steps_per_chunk * dt;
    EXPECT_NEAR(v[2], 0.0, 1e-12);
    EXPECT_NEAR(T[0], s.T, tol_T) << "t = " << c * steps_per_chunk * dt;
    worst_v = std::max(worst_v, std::hypot(v[0] - s.v[0], v[1] - s.v[1]));
    worst_T = std::max(worst_T, std::fabs(T[0] - s.T));
  }
  if (refresh.gas_step > 0) {
    std::printf("every %d on_update yes, gas updated every %d steps:", refresh.every,
                refresh.gas_step);
  } else {
    std::printf("every %d:", refresh.every);
  }
  std::printf(" largest |v - v_ode| = %.3g m/s (tol %.3g), |T - T_ode| = %.3g K (tol %.3g)\n",
              worst_v, tol_v, worst_T, tol_T);
  // The parcel really was accelerated and heated (guards against a vacuous comparison).
  EXPECT_GT(s.v[0], 50.0);
  EXPECT_GT(s.T, 296.0);
}

// every N = 1, 10 and 100, and on_update with a gas step of 10 DEM steps;
// CFDDEM_SINGLE_PARCEL_EVERY="1,2,5,..." runs other N (bench/fixes_tradeoff.py reads the errors
// this test prints).
std::vector<RefreshCase> single_parcel_refresh_cases() {
  std::vector<RefreshCase> cases;
  const char* list = std::getenv("CFDDEM_SINGLE_PARCEL_EVERY");
  if (!list) {
    cases = {{1, 0}, {10, 0}, {100, 0}};
  } else {
    for (const char* p = list; *p;) {
      char* end = nullptr;
      const long n = std::strtol(p, &end, 10);
      if (end == p || n < 1 || n > 1000000 || (*end != ',' && *end != '\0')) {
        std::fprintf(stderr,
                     "CFDDEM_SINGLE_PARCEL_EVERY: expected positive integers separated by commas, "
                     "got '%s'\n",
                     list);
        std::exit(2);
      }
      const bool repeated = std::any_of(cases.begin(), cases.end(),
                                        [n](const RefreshCase& c) { return c.every == n; });
      if (!repeated) cases.push_back({static_cast<int>(n), 0});
      p = *end == ',' ? end + 1 : end;
    }
  }
  cases.push_back({1000, 10});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(RefreshInterval, SingleParcel,
                         ::testing::ValuesIn(single_parcel_refresh_cases()),
                         [](const ::testing::TestParamInfo<RefreshCase>& param_info) {
                           const RefreshCase& c = param_info.param;
                           std::string name = "every_" + std::to_string(c.every);
                           if (c.gas_step > 0) {
                             name += "_on_update_gas_step_" + std::to_string(c.gas_step);
                           }
                           return name;
                         });

// Consecutive `run` commands re-apply the last step's force in setup, so splitting a run changes
// nothing, bit for bit (this is what keeps sub-cycled coupling exchange exact).
TEST(SplitRuns, EqualOneRunBitForBit) {
  auto run = [](const std::vector<int>& pieces) {
    Dem dem(MPI_COMM_WORLD);
    add_one_parcel_at_rest(dem, 1e-7);
    dem.cmds({kPostShock, "fix drag all gas/drag gas",
              "fix heat all gas/heat/gunn gas cp 840 T0 293", "fix integr all nve/sphere"});
    for (int n : pieces) dem.cmd("run " + std::to_string(n) + " pre no post no");
    auto v = dem.velocities();
    v.push_back(dem.temperatures("heat")[0]);
    v.push_back(dem.exchange_column("drag", 0)[0]);
    return v;
  };
  const auto one = run({600});
  const auto split = run({100, 200, 300});
  ASSERT_EQ(one.size(), split.size());
  for (std::size_t k = 0; k < one.size(); ++k) EXPECT_EQ(one[k], split[k]) << k;
}

// ... also when the exchange sums are reset between the runs, as the coupling does after each
// sub-cycle: a reset zeroes the sums, not the record of which parcel each row belongs to, so the
// next run still re-applies each parcel's last force rather than evaluating it afresh at the
// kicked velocity (and, with `every N`, keeps the drag's refresh state): motion and temperature
// as in one run, bit for bit.
TEST(SplitRuns, ExchangeResetsBetweenRunsLeaveTheMotionUnchanged) {
  auto run = [](const std::vector<int>& pieces, bool reset) {
    Dem dem(MPI_COMM_WORLD);
    add_one_parcel_at_rest(dem, 1e-7);
    dem.cmds({std::string(kPostShock) + " grad_p -1e5 0 0", "fix drag all gas/drag gas every 5",
              "fix pg all gas/pressure_gradient gas",
              "fix heat all gas/heat/gunn gas cp 840 T0 293", "fix integr all nve/sphere"});
    for (int n : pieces) {
      dem.cmd("run " + std::to_string(n) + " pre no post no");
      if (reset) {
        for (const char* id : {"drag", "pg", "heat"})
          dem.cmd(std::string("fix_modify ") + id + " reset_exchange");
      }
    }
    EXPECT_EQ(cfddem::FixGasExchange::find(dem.lmp(), "drag")->steps_accumulated(),
              reset ? 0 : 600);
    auto v = dem.velocities();
    v.push_back(dem.temperatures("heat")[0]);
    return v;
  };
  const auto one = run({600}, false);
  const auto split = run({100, 200, 300}, true);
  ASSERT_EQ(one.size(), split.size());
  for (std::size_t k = 0; k < one.size(); ++k) EXPECT_EQ(one[k], split[k]) << k;
}

// ---- pressure-gradient force ------------------------------------------------------------------

class PressureGradient : public ::testing::TestWithParam<int> {};

TEST_P(PressureGradient, AcceleratesAtMinusVolumeTimesGradientOverMass) {
  const int dimension = GetParam();
  const double dt = 1e-7, grad[2] = {-2e5, 1e5};
  Dem dem(MPI_COMM_WORLD);
  dem.cmds(preamble(dimension, 0.05, dt));
  for (const auto& l : parcel(1, 0.0, 0.0, 0.0, 0.0, 0.0)) dem.cmd(l);
  dem.cmds({"fix gas all gas/field/prescribed u 0 0 0 p 1e5 T 300 grad_p " + g17(grad[0]) + " " +
                g17(grad[1]) + " 0",
            "fix pg all gas/pressure_gradient gas", "fix integr all nve/sphere"});
  if (dimension == 2) dem.cmd("fix e2d all enforce2d");
  dem.cmd("run 1000");
  const double V = 4.0 / 3.0 * kPi * kRadius * kRadius * kRadius, t = 1000 * dt;
  const auto v = dem.velocities();
  EXPECT_DOUBLE_EQ(dem.lmp()->atom->rmass[0], kSphereMass);
  // Constant force: velocity Verlet is exact.
  EXPECT_NEAR(v[0], -V * grad[0] / kSphereMass * t, 1e-12 * std::fabs(grad[0] / kRhoP * t));
  EXPECT_NEAR(v[1], -V * grad[1] / kSphereMass * t, 1e-12 * std::fabs(grad[1] / kRhoP * t));
  EXPECT_NEAR(v[0], -grad[0] / kRhoP * t, 1e-10);  // = -∇p/ρ_p t
}

INSTANTIATE_TEST_SUITE_P(Dimensions, PressureGradient, ::testing::Values(2, 3));

// ---- contact model: hooke/stiffness with absolute damping (Table 1) --------------------------

// LIGGGHTS' hooke/stiffness with absolute_damping on uses F_n = k_n δ - γ_n v_n with γ_n taken
// as given (not multiplied by m*), i.e. m* δ'' + η_n δ' + k_n δ = 0 during contact, m* = m/2:
// ω0 = sqrt(k_n/m*), ζ = η_n/(2 sqrt(k_n m*)), t_c = π/(ω0 sqrt(1-ζ²)),
// e = exp(-ζπ/sqrt(1-ζ²)) (limitForce off, so contact ends exactly at δ = 0).
namespace {

struct Collision {
  double restitution, contact_time;
};

// Two parcels meeting head-on at +-v0 with time step dt: the restitution coefficient and the
// contact time (the crossings of zero overlap, interpolated within the step).
Collision head_on_collision(double dt, double v0) {
  const double gap = 2e-6;
  Dem dem(MPI_COMM_WORLD);
  dem.cmds(preamble(3, 0.005, dt));
  for (const auto& l : parcel(1, -kRadius - gap, 0.0, 0.0, v0, 0.0)) dem.cmd(l);
  for (const auto& l : parcel(2, kRadius + gap, 0.0, 0.0, -v0, 0.0)) dem.cmd(l);
  dem.cmds({"fix integr all nve/sphere", "run 0"});

  auto overlap = [&]() {
    const auto x = dem.positions();
    return 2.0 * kRadius - std::fabs(x[3] - x[0]);
  };
  double t = 0.0, t_start = -1.0, t_end = -1.0, previous = overlap();
  for (int step = 0; step < 20000 && t_end < 0.0; ++step) {
    dem.cmd("run 1 pre no post no");
    t += dt;
    const double now = overlap();
    if (t_start < 0.0 && previous < 0.0 && now >= 0.0) t_start = t - dt * now / (now - previous);
    if (t_start >= 0.0 && previous > 0.0 && now <= 0.0) t_end = t - dt * now / (now - previous);
    previous = now;
  }
  EXPECT_GT(t_start, 0.0);
  EXPECT_GT(t_end, t_start);
  dem.cmd("run 10 pre no post no");
  const auto v = dem.velocities();
  return {(v[3] - v[0]) / (2.0 * v0), t_end - t_start};
}

// The analytic linear spring-dashpot of Table 1's constants.
Collision linear_spring_dashpot() {
  const double m_eff = kSphereMass / 2.0;
  const double w0 = std::sqrt(kKn / m_eff), zeta = kEtaN / (2.0 * std::sqrt(kKn * m_eff));
  return {std::exp(-zeta * kPi / std::sqrt(1.0 - zeta * zeta)),
          kPi / (w0 * std::sqrt(1.0 - zeta * zeta))};
}

}  // namespace

TEST(HeadOnCollision, RestitutionAndContactTimeMatchLinearSpringDashpot) {
  const Collision exact = linear_spring_dashpot();
  const Collision c = head_on_collision(exact.contact_time / 2000.0, 1.0);
  EXPECT_NEAR(c.restitution, exact.restitution, 2e-3 * exact.restitution)
      << "analytic e = " << exact.restitution;
  EXPECT_NEAR(c.contact_time, exact.contact_time, 2e-3 * exact.contact_time)
      << "analytic t_c = " << exact.contact_time;
  EXPECT_NEAR(exact.restitution, 0.729, 0.001);  // Table 1's constants: e = 0.73, t_c = 6.8 us
  EXPECT_NEAR(exact.contact_time, 6.84e-6, 0.02e-6);
}

// The validation scene's DEM step, 0.4 us (in.curtain's `dt`), resolves the contact: 17 steps per
// contact, restitution within 1 % and contact time within 2 % of the analytic values. Printed
// also with 4 steps per contact (1.6 us), for docs/validation/model_sensitivity.md.
TEST(HeadOnCollision, TheSceneTimeStepResolvesTheContact) {
  const Collision exact = linear_spring_dashpot();
  for (const double dt : {1.6e-6, 4e-7}) {
    const Collision c = head_on_collision(dt, 1.0);
    std::printf("dt = %.1e s, %.1f steps per contact: e = %.4f (analytic %.4f), t_c %+.2f %%\n", dt,
                exact.contact_time / dt, c.restitution, exact.restitution,
                100.0 * (c.contact_time / exact.contact_time - 1.0));
    if (dt != 4e-7) continue;
    EXPECT_NEAR(c.restitution, exact.restitution, 0.01 * exact.restitution);
    EXPECT_NEAR(c.contact_time, exact.contact_time, 0.02 * exact.contact_time);
  }
}

// ---- accumulated exchange ---------------------------------------------------------------------

class Exchange : public ::testing::TestWithParam<bool> {};

// n_z either constant on the field fix or per parcel from a property/atom.
TEST_P(Exchange, EqualsNzTimesPerParticleValuesSummedOverSteps) {
  const bool per_atom_nz = GetParam();
  const double dt = 1e-7;
  Dem dem(MPI_COMM_WORLD);
  add_one_parcel_at_rest(dem, dt);
  for (const auto& l : parcel(2, 0.01, 0.0, 0.0, 50.0, -3.0)) dem.cmd(l);
  for (const auto& l : parcel(3, 0.0, 0.01, 0.0, -20.0, 8.0)) dem.cmd(l);
  std::vector<double> nz{1447.0, 1447.0, 1447.0};
  if (per_atom_nz) {
    nz = {1447.0, 20.0, 3.5};
    // LIGGGHTS needs a run between creating a property/atom and setting it.
    dem.cmds({"fix nzp all property/atom nz scalar yes no no 1", "run 0",
              "set atom 1 property/atom nz 1447", "set atom 2 property/atom nz 20",
              "set atom 3 property/atom nz 3.5",
              "fix gas all gas/field/prescribed u 302.4 0 0 p 308900 T 419 grad_p -1e5 0 0 "
              "alpha_g 0.8 nz property nz"});
  } else {
    dem.cmd(
        "fix gas all gas/field/prescribed u 302.4 0 0 p 308900 T 419 grad_p -1e5 0 0 "
        "alpha_g 0.8 nz 1447");
  }
  dem.cmds({"fix drag all gas/drag gas", "fix pg all gas/pressure_gradient gas",
            "fix heat all gas/heat/gunn gas cp 840 T0 293", "fix integr all nve/sphere", "run 0"});
  const auto T0 = dem.temperatures("heat");

  const int steps = 40;
  std::vector<double> drag_sum(9, 0.0), pg_sum(9, 0.0), heat_sum(3, 0.0);
  std::vector<double> drag_work(3, 0.0), pg_work(3, 0.0);  // Σ n_z F·u_p
  for (int s = 0; s < steps; ++s) {
    dem.cmd("run 1 pre no post no");
    const auto v = dem.velocities();
    std::vector<double> Fd(9), Fp(9);
    for (int k = 0; k < 3; ++k) {
      const auto drag_k = dem.fix_column("drag", k), pg_k = dem.fix_column("pg", k);
      for (int a = 0; a < 3; ++a) {
        Fd[3 * a + k] = drag_k[a], Fp[3 * a + k] = pg_k[a];
        drag_sum[3 * a + k] += nz[a] * drag_k[a];
        pg_sum[3 * a + k] += nz[a] * pg_k[a];
      }
    }
    // The fixes act at the half-kicked velocity: the step's end velocity less the second half
    // kick of their forces (the only ones on these separate parcels).
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < 3; ++k) {
        const int c = 3 * a + k;
        const double u_p = v[c] - 0.5 * dt * (Fd[c] + Fp[c]) / kSphereMass;
        drag_work[a] += nz[a] * Fd[c] * u_p;
        pg_work[a] += nz[a] * Fp[c] * u_p;
      }
    const auto Q = dem.fix_column("heat", 0);
    for (int a = 0; a < 3; ++a) heat_sum[a] += nz[a] * Q[a];
  }
  for (int k = 0; k < 3; ++k) {
    const auto ed = dem.exchange_column("drag", k), ep = dem.exchange_column("pg", k);
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(ed[a], drag_sum[3 * a + k]) << "drag parcel " << a + 1 << " component " << k;
      EXPECT_EQ(ep[a], pg_sum[3 * a + k]) << "pgrad parcel " << a + 1 << " component " << k;
    }
  }
  // The work column, to the round-off of the reconstructed velocity.
  const auto wd = dem.exchange_column("drag", 3), wp = dem.exchange_column("pg", 3);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NE(drag_work[a], 0.0);
    EXPECT_NEAR(wd[a], drag_work[a], 1e-12 * std::fabs(drag_work[a])) << "drag work " << a + 1;
    EXPECT_NEAR(wp[a], pg_work[a], 1e-12 * std::fabs(pg_work[a])) << "pgrad work " << a + 1;
  }
  const auto eq = dem.exchange_column("heat", 0);
  const auto T = dem.temperatures("heat");
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(eq[a], heat_sum[a]) << "heat parcel " << a + 1;
    EXPECT_NE(eq[a], 0.0);
    // The heat deposited is exactly the energy the parcel gained (to round-off).
    EXPECT_NEAR(eq[a] * dt, nz[a] * kSphereMass * kCpP * (T[a] - T0[a]),
                1e-10 * std::fabs(eq[a] * dt));
  }
  auto* drag = cfddem::FixGasExchange::find(dem.lmp(), "drag");
  EXPECT_EQ(drag->steps_accumulated(), steps);
  // The global vector (thermo f_drag[1] ... f_drag[4]) is the sum over parcels, column by column.
  EXPECT_DOUBLE_EQ(drag->compute_vector(0), drag_sum[0] + drag_sum[3] + drag_sum[6]);
  for (const char* id : {"drag", "pg", "heat"}) {
    auto* fix = cfddem::FixGasExchange::find(dem.lmp(), id);
    for (int k = 0; k < fix->exchange_columns(); ++k) {
      const auto column = dem.exchange_column(id, k);
      EXPECT_DOUBLE_EQ(fix->compute_vector(k), column[0] + column[1] + column[2])
          << id << " column " << k;
      EXPECT_EQ(fix->extlist[k], 1) << id << " column " << k;  // extensive
    }
    // Last, the steps the sums are over (for a script: f_ID[N+1]), not normalised by thermo.
    ASSERT_EQ(fix->size_vector, fix->exchange_columns() + 1);
    EXPECT_EQ(fix->compute_vector(fix->exchange_columns()), steps) << id;
    EXPECT_EQ(fix->extlist[fix->exchange_columns()], 0) << id;
  }
  // Reset from C++ and from the script.
  drag->reset_exchange();
  EXPECT_EQ(drag->steps_accumulated(), 0);
  EXPECT_EQ(drag->compute_vector(drag->exchange_columns()), 0.0);
  EXPECT_EQ(dem.exchange_column("drag", 0)[1], 0.0);
  EXPECT_EQ(drag->compute_vector(0), 0.0);
  dem.cmd("fix_modify heat reset_exchange");
  EXPECT_EQ(dem.exchange_column("heat", 0)[2], 0.0);
}

INSTANTIATE_TEST_SUITE_P(Multiplicity, Exchange, ::testing::Values(false, true));

namespace {
// Parcel 1 at rest and parcel 2 at 10 m/s in the post-shock gas (n_z 1447), with `drag_fix`.
void two_parcels_in_post_shock_gas(Dem& dem, const std::string& drag_fix) {
  add_one_parcel_at_rest(dem, 1e-7);
  for (const auto& l : parcel(2, 0.01, 0.0, 0.0, 10.0, 0.0)) dem.cmd(l);
  dem.cmds({std::string(kPostShock) + " nz 1447", drag_fix, "fix integr all nve/sphere"});
}
}  // namespace

// A parcel created after others were deleted lands in a slot holding stale data: it must start
// with no exchange and a fresh evaluation.
TEST(Exchange, NewParcelStartsFromZero) {
  Dem dem(MPI_COMM_WORLD);
  two_parcels_in_post_shock_gas(dem, "fix drag all gas/drag gas every 5");
  dem.cmds({"run 20", "group first id 1", "delete_atoms group first compress no"});
  for (const auto& l : parcel(3, 0.0, 0.01, 0.0, 0.0, 0.0)) dem.cmd(l);
  dem.cmd("run 3 pre no post no");
  auto* drag = cfddem::FixGasExchange::find(dem.lmp(), "drag");
  LAMMPS_NS::Atom* atom = dem.lmp()->atom;
  ASSERT_EQ(atom->nlocal, 2);
  const int fresh = atom->map(3);
  ASSERT_GE(fresh, 0);
  // 3 accumulated steps of a parcel at rest in the gas: F is nearly constant, ~3 n_z F.
  const double F = drag->array_atom[fresh][0];
  EXPECT_GT(F, 0.0);
  EXPECT_NEAR(drag->exchange(fresh, 0), 3 * 1447 * F, 1e-3 * 3 * 1447 * F);
  EXPECT_GT(drag->array_atom[fresh][3], 1e4);  // Re of a parcel at rest in the post-shock gas
}

// The thermo sums (compute_vector) follow parcels deleted between runs: they were cached on the
// step and the step count alone, so `run 0` after a delete_atoms still printed the old sum.
TEST(Exchange, GlobalSumsFollowDeletedParcels) {
  Dem dem(MPI_COMM_WORLD);
  two_parcels_in_post_shock_gas(dem, "fix drag all gas/drag gas");
  dem.cmd("run 10");
  auto* drag = cfddem::FixGasExchange::find(dem.lmp(), "drag");
  LAMMPS_NS::Atom* atom = dem.lmp()->atom;
  const double both = drag->compute_vector(0);
  const double second = drag->exchange(atom->map(2), 0);
  ASSERT_GT(both - second, 0.1 * both);  // the first parcel's share is not negligible
  dem.cmds({"group first id 1", "delete_atoms group first compress no", "run 0"});
  EXPECT_DOUBLE_EQ(drag->compute_vector(0), second);
}

// ... also when as many parcels are created as were deleted, so that the count is unchanged
// (the cache was keyed on it too), and for every fix alike: a renumbered parcel's sums start from
// zero at the set-up in gas/heat/gunn too (they once lingered there until its first step).
TEST(Exchange, GlobalSumsFollowReplacedParcels) {
  Dem dem(MPI_COMM_WORLD);
  two_parcels_in_post_shock_gas(dem, "fix drag all gas/drag gas");
  dem.cmds({"fix heat all gas/heat/gunn gas cp 840 T0 300", "run 10"});
  auto* drag = cfddem::FixGasExchange::find(dem.lmp(), "drag");
  auto* heat = cfddem::FixGasExchange::find(dem.lmp(), "heat");
  ASSERT_GT(drag->compute_vector(0), 0.0);
  dem.cmds({"group first id 1", "delete_atoms group first compress yes"});
  for (const auto& l : parcel(2, 0.0, 0.01, 0.0, 0.0, 0.0)) dem.cmd(l);
  dem.cmd("run 0");
  LAMMPS_NS::Atom* atom = dem.lmp()->atom;
  ASSERT_EQ(atom->natoms, 2);
  for (auto* fix : {drag, heat}) {
    double sum = 0.0;
    for (int i = 0; i < atom->nlocal; ++i) sum += fix->exchange(i, 0);
    EXPECT_DOUBLE_EQ(fix->compute_vector(0), sum) << fix->id;
    EXPECT_EQ(sum, 0.0) << fix->id << ": both parcels are new to it (renumbered, created)";
  }
}

// The global sums asked for between runs, after parcels were deleted (without renumbering) and
// as many created: the cache key (step, step count, number of parcels) is the same, the sums are
// not (they still held the deleted parcel's).
TEST(Exchange, GlobalSumsFollowParcelsReplacedBetweenRuns) {
  Dem dem(MPI_COMM_WORLD);
  two_parcels_in_post_shock_gas(dem, "fix drag all gas/drag gas");
  dem.cmd("run 5");
  auto* drag = cfddem::FixGasExchange::find(dem.lmp(), "drag");
  ASSERT_GT(drag->compute_vector(0), 0.0);
  dem.cmds({"group first id 1", "delete_atoms group first compress no"});
  for (const auto& l : parcel(3, 0.0, 0.01, 0.0, 0.0, 0.0)) dem.cmd(l);
  LAMMPS_NS::Atom* atom = dem.lmp()->atom;
  ASSERT_EQ(atom->natoms, 2);
  double sum = 0.0;
  for (int i = 0; i < atom->nlocal; ++i) sum += drag->exchange(i, 0);
  EXPECT_DOUBLE_EQ(drag->compute_vector(0), sum);
}

// A parcel resized between runs (`set ... diameter`): its coefficients are of the new size from
// the set-up on, whatever `every` (the old K was kept, against a mass 8 times smaller: with
// `every 1` the old force was re-applied at the set-up, with `every 100` the drag went unstable).
TEST(Refresh, ResizedParcelIsEvaluatedAfreshAtTheSetUp) {
  const double mu = 2.4e-5, small_diameter = kRadius;  // half the diameter
  for (const char* every : {"1", "100"}) {
    Dem dem(MPI_COMM_WORLD);
    add_one_parcel_at_rest(dem, 1e-7);
    dem.cmds(
        {std::string(kPostShock) + " mu " + g17(mu),
         std::string("fix drag all gas/drag gas law stokes volume_fraction off every ") + every,
         "fix integr all nve/sphere", "run 50",
         "set atom 1 diameter " + g17(small_diameter) + " density " + g17(kRhoP), "run 0"});
    const double K = dem.fix_column("drag", 5)[0];  // Stokes: K = 3 pi mu d
    EXPECT_NEAR(K, 3.0 * kPi * mu * small_diameter, 1e-12 * K) << "every " << every;
    const double u_p = dem.velocities()[0];
    EXPECT_NEAR(dem.fix_column("drag", 0)[0], K * (302.4 - u_p), 1e-12 * K * 302.4)
        << "every " << every << ": the force of the new size at the set-up";
  }
}

// `timestep 0` between runs: a step of no length heats the parcel by nothing, and Q is the rate
// G (T_g - T_p) (energy / dt made Q, and every later exchange sum, NaN).
TEST(HeatGunn, ZeroTimestepGivesTheRateAndLeavesTheSumsFinite) {
  Dem dem(MPI_COMM_WORLD);
  add_one_parcel_at_rest(dem, 1e-7);
  dem.cmds({kPostShock, "fix heat all gas/heat/gunn gas cp 840 T0 300", "fix integr all nve/sphere",
            "run 2", "timestep 0", "run 2"});
  const double Q = dem.fix_column("heat", 0)[0], G = dem.fix_column("heat", 2)[0];
  const double T_g = dem.fix_column("heat", 3)[0];
  const double T_p = dem.temperatures("heat")[0];
  EXPECT_NEAR(Q, G * (T_g - T_p), 1e-12 * std::fabs(Q));
  dem.cmds({"timestep 1e-7", "run 2"});
  auto* heat = cfddem::FixGasExchange::find(dem.lmp(), "heat");
  EXPECT_TRUE(std::isfinite(heat->compute_vector(0)));
  EXPECT_GT(dem.fix_column("heat", 0)[0], 0.0);
}

// A gas field redefined under the same ID between runs: the fixes evaluate the new gas from the
// set-up on, whatever `every` (with `every 1000` they kept the old gas's coefficients, and the
// parcel went on accelerating in a gas now at rest).
TEST(ExternalField, RedefinedFieldIsUsedAtOnce) {
  for (const char* every : {"1", "1000"}) {
    Dem dem(MPI_COMM_WORLD);
    add_one_parcel_at_rest(dem, 1e-7);
    dem.cmds({kPostShock, std::string("fix drag all gas/drag gas every ") + every,
              "fix heat all gas/heat/gunn gas cp 840 T0 300 every " + std::string(every),
              "fix integr all nve/sphere", "run 100",
              "fix gas all gas/field/prescribed u -10 0 0 p 308900 T 250", "run 0"});
    // At the set-up already, for every fix (gas/heat/gunn kept the old gas there).
    EXPECT_EQ(dem.fix_column("drag", 6)[0], -10.0) << "every " << every;
    EXPECT_EQ(dem.fix_column("heat", 3)[0], 250.0) << "every " << every;
    dem.cmd("run 3");
    const double u_g = dem.fix_column("drag", 6)[0], F = dem.fix_column("drag", 0)[0];
    const double T_g = dem.fix_column("heat", 3)[0], Q = dem.fix_column("heat", 0)[0];
    EXPECT_EQ(u_g, -10.0) << "every " << every;
    EXPECT_LT(F, 0.0) << "every " << every << ": the parcel (moving at +x) is slowed";
    EXPECT_EQ(T_g, 250.0) << "every " << every;
    EXPECT_LT(Q, 0.0) << "every " << every << ": the parcel (at ~300 K) now cools";
  }
}

// gas/heat/gunn evaluates the parcels at the set-up, as the force fixes do: the step-0 outputs
// (thermo, dumps) are the heat rate G (T_g - T_p) of the gas they are in, not zero.
TEST(HeatGunn, OutputsAtTheSetUpAreThoseOfTheGas) {
  Dem dem(MPI_COMM_WORLD);
  add_one_parcel_at_rest(dem, 1e-7);
  dem.cmds({kPostShock, "fix heat all gas/heat/gunn gas cp 840 T0 293", "run 0"});
  const double Q = dem.fix_column("heat", 0)[0], Nu = dem.fix_column("heat", 1)[0];
  const double G = dem.fix_column("heat", 2)[0];
  EXPECT_GT(Nu, 2.0);
  EXPECT_DOUBLE_EQ(Q, G * (419.0 - 293.0));
}

// `volume_fraction on|off` switches Ψ whatever the order of the keywords; `phi_cap` only sets
// the cap. (`off` then `on` used to leave Ψ off, and a later `phi_cap` to switch it back on.)
TEST(DragArguments, VolumeFractionSwitchIsOrderIndependent) {
  Dem dem(MPI_COMM_WORLD);
  dem.cmds(preamble(3, 0.05, 1e-7));
  // (A keyword given twice is an error: fixes.bad_argument.drag_keyword_twice.)
  dem.cmds({kPostShock, "fix d1 all gas/drag gas volume_fraction on",
            "fix d2 all gas/drag gas volume_fraction off phi_cap 0.2",
            "fix d3 all gas/drag gas phi_cap 0.2 volume_fraction on",
            "fix d4 all gas/drag gas phi_cap 0.2 volume_fraction off"});
  const auto cap = [&](const char* id) {
    return dynamic_cast<cfddem::FixGasDrag*>(cfddem::FixGasExchange::find(dem.lmp(), id))
        ->phi_cap();
  };
  EXPECT_EQ(cap("d1"), 0.3);
  EXPECT_LT(cap("d2"), 0.0);
  EXPECT_EQ(cap("d3"), 0.2);
  EXPECT_LT(cap("d4"), 0.0);
}

// Parcels LIGGGHTS inserts during a run, on a step between refreshes (here step 17, refresh
// every 5), are evaluated on arrival: the owner checks, skipped on most steps, run whenever the
// local parcels may have changed (re-neighbouring, a new number of them, a new run). Insertions
// at steps 1, 9 and 17, four parcels each, at rest. (Fails if the checks run only per run.)
TEST(Exchange, ParcelsInsertedDuringARunAreEvaluatedOnArrival) {
  Dem dem(MPI_COMM_WORLD);
  dem.cmds(preamble(3, 0.01, 1e-7));
  dem.cmds({"fix pts all particletemplate/sphere 15485863 atom_type 1 density constant " +
                g17(kRhoP) + " radius constant " + g17(kRadius),
            "fix pdd all particledistribution/discrete 32452843 1 pts 1.0",
            "region ins block -0.008 0.008 -0.008 0.008 -0.008 0.008 units box",
            std::string(kPostShock) + " nz 1447", "fix drag all gas/drag gas every 5",
            "fix integr all nve/sphere",
            "fix ins all insert/rate/region seed 49979687 distributiontemplate pdd nparticles 30 "
            "particlerate 5e6 insert_every 8 overlapcheck yes vel constant 0 0 0 region ins",
            "run 17"});
  LAMMPS_NS::Atom* atom = dem.lmp()->atom;
  ASSERT_EQ(atom->natoms, 12);
  auto* drag = cfddem::FixGasExchange::find(dem.lmp(), "drag");
  const cfddem::GasAtPoint g = prescribed_gas(dem);
  const double Re_at_rest = g.rho * g.u[0] * 2.0 * kRadius / g.mu;
  for (int tag = 1; tag <= 12; ++tag) {
    const int i = atom->map(tag);
    ASSERT_GE(i, 0);
    const double F = drag->array_atom[i][0];
    EXPECT_GT(F, 0.0) << "parcel " << tag;
    if (tag > 8) {  // arrived at step 17: refreshed at rest, one step accumulated
      EXPECT_NEAR(drag->array_atom[i][3], Re_at_rest, 1e-12 * Re_at_rest) << "parcel " << tag;
      EXPECT_EQ(drag->exchange(i, 0), 1447 * F) << "parcel " << tag;
    } else {  // 17 or 9 steps accumulated of a slowly accelerating parcel
      const double steps = tag <= 4 ? 17 : 9;
      EXPECT_NEAR(drag->exchange(i, 0), steps * 1447 * F, 1e-3 * steps * 1447 * F)
          << "parcel " << tag;
    }
  }
}

// gas/heat/gunn keeps each parcel's step factor exp(-dt/τ) - 1 from its refresh; a new timestep
// between runs must renew it, refresh due or not (every 10, the second run starts mid-interval).
TEST(HeatGunn, StepFactorFollowsATimestepChange) {
  Dem dem(MPI_COMM_WORLD);
  add_one_parcel_at_rest(dem, 1e-7);
  dem.cmds({kPostShock, "fix heat all gas/heat/gunn gas cp 840 T0 293 every 10",
            "fix integr all nve/sphere", "run 5", "timestep 3e-7", "run 2"});
  auto* heat = cfddem::FixGasExchange::find(dem.lmp(), "heat");
  const double* c = heat->array_atom[0];  // Q Nu G Tg decay
  const double heat_capacity = kSphereMass * kCpP;
  EXPECT_EQ(c[4], cfddem::models::relaxation_decay(c[2], heat_capacity, 3e-7));
  // And the last step used it: Q = m c ΔT/dt with ΔT = (T_p - T_g) decay of the step before.
  const double T = dem.temperatures("heat")[0];
  const double T_before = (T - c[3] * (-c[4])) / (1.0 + c[4]);  // invert T = T0 + (T0 - Tg) decay
  EXPECT_GT(c[0], 0.0);
  EXPECT_NEAR(heat_capacity * (T - T_before) / 3e-7, c[0], 1e-8 * c[0]);
}

// ... and when the timestep changes during a run: `fix dt/reset`, defined after the heat fix,
// sets dt = 3e-7 s in its set-up, after gas/heat/gunn's set-up took dt = 1e-7 s. The heat must
// then follow the exact step of the new dt, and report the energy the parcel gained (the coupling
// deposits Σ n_z Q × dt). With the step factor of the old dt the parcel heated three times too
// slowly while Σ Q dt claimed the full rate.
TEST(HeatGunn, StepFactorFollowsATimestepChangeDuringARun) {
  const double dt = 3e-7;
  Dem dem(MPI_COMM_WORLD);
  add_one_parcel_at_rest(dem, 1e-7);
  dem.cmds({kPostShock, "fix heat all gas/heat/gunn gas cp 840 T0 293 every 10",
            "fix integr all nve/sphere",
            "fix dtr all dt/reset 1 1e-9 " + g17(dt) + " 1.0 units box", "run 5"});
  const double T0 = 293.0;
  ASSERT_EQ(dem.lmp()->update->dt, dt);
  const double* c = cfddem::FixGasExchange::find(dem.lmp(), "heat")->array_atom[0];
  const double heat_capacity = kSphereMass * kCpP;
  EXPECT_EQ(c[4], cfddem::models::relaxation_decay(c[2], heat_capacity, dt));
  // Five exact steps of dt with G and T_g frozen (no refresh since the set-up, every 10).
  const double T = dem.temperatures("heat")[0];
  EXPECT_NEAR(T, c[3] + (T0 - c[3]) * std::exp(-5 * dt * c[2] / heat_capacity), 1e-12 * T);
  EXPECT_NEAR(dem.exchange_column("heat", 0)[0] * dt, heat_capacity * (T - T0),
              1e-9 * heat_capacity * (T - T0));
}

// At dt/τ >= 1e-3 the step factor is expm1, not the series (the refresh's fall-back loop;
// at dt/τ = 0.1 the two differ).
TEST(HeatGunn, LargeStepFactorIsTheExactExponential) {
  const double dt = 5e-3;  // dt/τ ≈ 0.1 for a Table 1 parcel in the post-shock gas
  Dem dem(MPI_COMM_WORLD);
  add_one_parcel_at_rest(dem, dt);
  dem.cmds({kPostShock, "fix heat all gas/heat/gunn gas cp 840 T0 293", "fix integr all nve/sphere",
            "run 3"});
  const double* c = cfddem::FixGasExchange::find(dem.lmp(), "heat")->array_atom[0];
  const double x = cfddem::models::relaxation_exponent(c[2], kSphereMass * kCpP, dt);
  ASSERT_GT(std::fabs(x), cfddem::models::kRelaxationSeriesLimit);
  EXPECT_EQ(c[4], std::expm1(x));
  EXPECT_NE(c[4], cfddem::models::relaxation_decay_series(x));
}

// The parcel moves like one real particle whatever n_z is.
TEST(CoarseGraining, MotionIndependentOfNz) {
  auto run = [](const char* nz) {
    Dem dem(MPI_COMM_WORLD);
    add_one_parcel_at_rest(dem, 1e-7);
    dem.cmds({std::string(kPostShock) + " grad_p -1e5 0 0 nz " + nz, "fix drag all gas/drag gas",
              "fix pg all gas/pressure_gradient gas", "fix integr all nve/sphere", "run 300"});
    return std::make_pair(dem.velocities()[0], dem.exchange_column("drag", 0)[0]);
  };
  const auto one = run("1"), many = run("1447");
  EXPECT_EQ(one.first, many.first);
  EXPECT_NEAR(many.second, 1447.0 * one.second, 1e-13 * std::fabs(many.second));
}

// ---- one pass for adjacent fixes -------------------------------------------------------------

// Gas exchange fixes that follow each other among the post_force fixes share one pass over the
// parcels and one sample of the gas per step; a force fix between them (here `addforce 0 0 0`,
// which changes no force) separates their passes, and each samples the gas itself. Either way
// every parcel gets the same forces in the same order, so the results agree to the bit. 216
// jittered parcels in contact (four blocks of the pass), a gas that varies in space.
TEST(OnePass, AdjacentFixesGiveTheResultsOfSeparatePasses) {
  struct GradedGas final : cfddem::GasField {
    void sample(int n, const double* x, cfddem::GasAtPoint* out) const override {
      for (int i = 0; i < n; ++i) {
        cfddem::GasAtPoint& g = out[i];
        g = cfddem::GasAtPoint{};
        g.u[0] = 300.0 + 2e4 * x[3 * i + 1];
        g.u[1] = -1e4 * x[3 * i + 2];
        g.p = 3e5 - 1e6 * x[3 * i];
        g.grad_p[0] = -1e6;
        g.T = 419.0 + 1e4 * x[3 * i + 1];
        g.rho = g.p / (287.0 * g.T);
        g.alpha_g = 0.9 - 20.0 * std::fabs(x[3 * i + 2]);
        g.mu = 2.4e-5, g.kappa = 0.034, g.sound_speed = 410.0;
      }
      points += n;
    }
    mutable long points = 0;
  };
  struct Outcome {
    std::vector<double> values;
    long points_per_step = 0;
  };
  const auto run = [](int every, bool separated) {
    GradedGas field;
    Dem dem(MPI_COMM_WORLD);
    dem.cmds(preamble(3, 0.003, 1e-7));
    dem.cmds({"lattice sc 0.0009 origin 0.5 0.5 0.5",
              "region cube block -0.003 0.0027 -0.003 0.0027 -0.003 0.0027 units box",
              "create_atoms 1 region cube",
              "set group all diameter " + g17(2 * kRadius) + " density " + g17(kRhoP),
              "set group all mass " + g17(kSphereMass), "variable vx atom normal(0.0,0.5,48271)",
              "variable vy atom normal(0.0,0.5,10007)", "variable vz atom normal(0.0,0.5,7919)",
              "velocity all set v_vx v_vy v_vz units box",
              "fix gas all gas/field/external nz 1447"});
    const std::string e = " every " + std::to_string(every);
    dem.cmd("fix drag all gas/drag gas" + e);
    if (separated) dem.cmd("fix zero1 all addforce 0 0 0");
    dem.cmd("fix pg all gas/pressure_gradient gas" + e);
    if (separated) dem.cmd("fix zero2 all addforce 0 0 0");
    dem.cmds({"fix heat all gas/heat/gunn gas cp 840 T0 293" + e, "fix integr all nve/sphere"});
    cfddem::FixGasField::find(dem.lmp(), "gas")->attach(&field);
    dem.cmd("run 10");
    const long before = field.points;
    dem.cmd("run 60 pre no post no");
    Outcome out;
    out.points_per_step = (field.points - before) / 60;
    auto append = [&out](const std::vector<double>& a) {
      out.values.insert(out.values.end(), a.begin(), a.end());
    };
    append(dem.positions());
    append(dem.velocities());
    append(dem.temperatures("heat"));
    for (int col = 0; col < 14; ++col) append(dem.fix_column("drag", col));
    for (int col = 0; col < 8; ++col) append(dem.fix_column("pg", col));
    for (int col = 0; col < 7; ++col) append(dem.fix_column("heat", col));
    return out;
  };
  for (const int every : {1, 3}) {
    const Outcome one_pass = run(every, false), separate = run(every, true);
    ASSERT_EQ(one_pass.values.size(), separate.values.size());
    int differing = 0;
    for (std::size_t k = 0; k < one_pass.values.size(); ++k)
      differing += one_pass.values[k] != separate.values[k];
    EXPECT_EQ(differing, 0) << "every " << every;
    if (every == 1) {  // one sample of the 216 parcels per step, against one per fix
      EXPECT_EQ(one_pass.points_per_step, 216);
      EXPECT_EQ(separate.points_per_step, 3 * 216);
    }
  }
}

// The coupling's path: a gas/field/external fix with a C++ GasField attached.
TEST(ExternalField, CouplingAttachesItsOwnField) {
  struct LinearShear final : cfddem::GasField {
    void sample(int n, const double* x, cfddem::GasAtPoint* out) const override {
      for (int i = 0; i < n; ++i) {
        out[i] = cfddem::GasAtPoint{};
        out[i].rho = 1.2;
        out[i].u[0] = 1000.0 * x[3 * i + 1];  // depends on position: sampled per parcel
        out[i].p = 1e5;
        out[i].T = 300.0;
        out[i].mu = 1.8e-5;
        out[i].kappa = 0.026;
        out[i].sound_speed = 347.0;
        ++calls;
      }
    }
    mutable long calls = 0;
  } field;
  Dem dem(MPI_COMM_WORLD);
  add_two_parcels_at_rest(dem);
  dem.cmds({"fix gas all gas/field/external nz 10", "fix drag all gas/drag gas law stokes",
            "fix heat all gas/heat/gunn gas cp 840 T0 300", "fix integr all nve/sphere"});
  cfddem::FixGasField::find(dem.lmp(), "gas")->attach(&field);
  dem.cmd("run 10");
  const auto v = dem.velocities();
  EXPECT_GT(v[0], 0.0);
  EXPECT_LT(v[3], 0.0);
  EXPECT_NEAR(v[0] / v[3], -0.5, 1e-3);  // Stokes drag is linear in the slip
  // One sample per step shared by both fixes: 2 parcels × (10 steps + setup).
  EXPECT_EQ(field.calls, 2 * 11);
}

// `sample on_update`: the field is sampled again only when the coupling says it changed or the
// rank's parcels changed; in between the parcels see the gas of the last sample.
TEST(ExternalField, SampleOnUpdateReusesTheLastSample) {
  struct CountingField final : cfddem::GasField {
    void sample(int n, const double* /*x*/, cfddem::GasAtPoint* out) const override {
      last_n = n;
      for (int i = 0; i < n; ++i) {
        out[i] = cfddem::GasAtPoint{};
        out[i].rho = 1.2, out[i].u[0] = speed, out[i].p = 1e5, out[i].T = 300.0;
        out[i].mu = 1.8e-5, out[i].kappa = 0.026, out[i].sound_speed = 347.0;
      }
      ++batches;
    }
    double speed = 10.0;
    mutable long batches = 0;
    mutable int last_n = 0;
  } field;
  Dem dem(MPI_COMM_WORLD);
  add_two_parcels_at_rest(dem);
  dem.cmds({"fix gas all gas/field/external nz 10 sample on_update",
            "fix drag all gas/drag gas law stokes", "fix integr all nve/sphere"});
  cfddem::FixGasField* gas = cfddem::FixGasField::find(dem.lmp(), "gas");
  gas->attach(&field);
  dem.cmd("run 10");
  EXPECT_EQ(field.batches, 1);  // setup; the 10 steps reuse it
  field.speed = -10.0;          // a new gas state the fix does not know of yet
  dem.cmd("run 5 pre no post no");
  EXPECT_EQ(field.batches, 1);
  EXPECT_GT(dem.velocities()[0], 0.0);  // still accelerated by the old +10 m/s
  gas->gas_updated();                   // what the coupling does after each gas step
  dem.cmd("run 5 pre no post no");
  EXPECT_EQ(field.batches, 2);
  // A new parcel (the run's set-up re-samples too): the sample covers all three.
  for (const auto& l : parcel(3, 0.03, 0.0, 0.0, 0.0, 0.0)) dem.cmd(l);
  dem.cmd("run 4");
  EXPECT_EQ(field.batches, 3);
  EXPECT_EQ(field.last_n, 3);
}

// `on_update yes`: the coefficients are refreshed at the first step after gas_updated(), however
// far the next multiple of `every` is; without it, or without an update, they stay as they were.
TEST(ExternalField, OnUpdateRefreshesWhenTheGasIsUpdated) {
  struct SettableField final : cfddem::GasField {
    void sample(int n, const double* /*x*/, cfddem::GasAtPoint* out) const override {
      for (int i = 0; i < n; ++i) {
        out[i] = cfddem::GasAtPoint{};
        out[i].rho = 1.2, out[i].u[0] = speed, out[i].p = 1e5, out[i].T = 300.0;
        out[i].mu = 1.8e-5, out[i].kappa = 0.026, out[i].sound_speed = 347.0;
      }
    }
    double speed = 10.0;
  } field;
  Dem dem(MPI_COMM_WORLD);
  add_two_parcels_at_rest(dem);
  // One parcel each: two drag fixes on one parcel are refused.
  dem.cmds(
      {"group first id 1", "group second id 2", "fix gas all gas/field/external sample on_update",
       "fix updated first gas/drag gas law stokes every 1000 on_update yes",
       "fix scheduled second gas/drag gas law stokes every 1000", "fix integr all nve/sphere"});
  cfddem::FixGasField* gas = cfddem::FixGasField::find(dem.lmp(), "gas");
  gas->attach(&field);
  auto u_g_used = [&dem](const char* id) {  // column 7 (u_g x) of the fix's parcel
    const int parcel = std::string(id) == "updated" ? 1 : 2;
    return cfddem::FixGasExchange::find(dem.lmp(), id)->array_atom[dem.lmp()->atom->map(parcel)][6];
  };
  dem.cmd("run 10");
  EXPECT_EQ(u_g_used("updated"), 10.0);
  EXPECT_EQ(u_g_used("scheduled"), 10.0);
  field.speed = -10.0;
  gas->gas_updated();
  dem.cmd("run 5 pre no post no");
  EXPECT_EQ(u_g_used("updated"), -10.0);   // refreshed at step 11
  EXPECT_EQ(u_g_used("scheduled"), 10.0);  // next refresh at step 1000
  field.speed = 20.0;                      // changed without telling the fixes
  dem.cmd("run 5 pre no post no");
  EXPECT_EQ(u_g_used("updated"), -10.0);
}

// `sample on_update` also re-samples, without being told, when LIGGGHTS re-orders the parcels
// (here its spatial sort, every step: parcel 1 moves past parcel 2 into a lower bin along x, in
// the same y and z bin row, 0.95 mm apart in y so that they do not touch).
TEST(ExternalField, SampleOnUpdateResamplesWhenTheParcelsAreReordered) {
  struct CountingField final : cfddem::GasField {
    void sample(int n, const double* /*x*/, cfddem::GasAtPoint* out) const override {
      for (int i = 0; i < n; ++i) {
        out[i] = cfddem::GasAtPoint{};
        out[i].rho = 1.2, out[i].p = 1e5, out[i].T = 300.0;
        out[i].mu = 1.8e-5, out[i].kappa = 0.026, out[i].sound_speed = 347.0;
      }
      ++batches;
    }
    mutable long batches = 0;
  } field;
  Dem dem(MPI_COMM_WORLD);
  dem.cmds(preamble(3, 0.05, 1e-5));
  for (const auto& l : parcel(1, 0.0025, 0.00003, 0.0, -20.0, 0.0)) dem.cmd(l);
  for (const auto& l : parcel(2, 0.0012, 0.00098, 0.0, 0.0, 0.0)) dem.cmd(l);
  dem.cmds({"atom_modify sort 1 0.001", "neigh_modify every 1 delay 0 check no",
            "fix gas all gas/field/external nz 10 sample on_update",
            "fix drag all gas/drag gas law stokes", "fix integr all nve/sphere"});
  cfddem::FixGasField::find(dem.lmp(), "gas")->attach(&field);
  dem.cmd("run 1");
  const long after_setup = field.batches;
  const std::vector<double> before = dem.positions();
  dem.cmd("run 10 pre no post no");
  ASSERT_LT(dem.positions()[0], before[3] - 5e-4) << "parcel 1 did not pass parcel 2";
  EXPECT_GT(field.batches, after_setup);      // the re-sort changed the order at least once
  EXPECT_LE(field.batches, after_setup + 2);  // but not every step
}

// ---- what a refresh stores: the models' values ------------------------------------------------

namespace {
// The velocity a force fix acted at in the last step of separate parcels (nve/sphere kicks by
// half the step's force after post_force): v_end - dt/2 F/m_p, F the fixes' forces of the step.
std::vector<double> half_kicked(const Dem& dem, const std::vector<std::vector<double>>& forces,
                                double dt) {
  std::vector<double> u = dem.velocities();
  for (const auto& F : forces)
    for (std::size_t k = 0; k < u.size(); ++k) u[k] -= 0.5 * dt * F[k] / kSphereMass;
  return u;
}

// The Re and M gas/drag stored for parcel 1 at its last refresh are those of the slip
// g.u - u_eval (the velocity the refresh should have evaluated), to round-off.
void expect_refreshed_at(const Dem& dem, const cfddem::GasAtPoint& g, const double* u_eval,
                         const std::string& where) {
  double slip[3];
  for (int k = 0; k < 3; ++k) slip[k] = g.u[k] - u_eval[k];
  const double speed = std::sqrt(slip[0] * slip[0] + slip[1] * slip[1] + slip[2] * slip[2]);
  const double Re = dem.fix_column("drag", 3)[0], M = dem.fix_column("drag", 4)[0];
  EXPECT_NEAR(Re, g.rho * speed * 2.0 * kRadius / g.mu, 1e-12 * Re) << where;
  EXPECT_NEAR(M, speed / g.sound_speed, 1e-12 * M) << where;
}
// Column `col` and the two after it of a fix, by tag: x, y, z of each parcel.
std::vector<double> fix_vector(const Dem& dem, const char* id, int col) {
  std::vector<double> out;
  const auto x = dem.fix_column(id, col), y = dem.fix_column(id, col + 1),
             z = dem.fix_column(id, col + 2);
  for (std::size_t a = 0; a < x.size(); ++a) out.insert(out.end(), {x[a], y[a], z[a]});
  return out;
}
}  // namespace

// The coefficients the fixes store at a refresh are the models of drag_models.h and
// heat_models.h (in their tabulated forms), to round-off: K = 3 pi mu d Φ(Re, M) Ψ(1 - alpha_g);
// Nu = Gunn(alpha_g, Re, Pr) with `prandtl gas` (Pr = mu c_p / kappa = 0.9 here, not the default
// 0.7), G = pi d kappa Nu, the step factor expm1(-dt G / (m c)); and the work column n_z F·u_p
// counts all three components. Parcel 1 is in the group of gas/drag (every 2), parcel 2 is not:
// gas/heat/gunn, on another group than gas/drag, computes Re itself, at each parcel's current
// velocity (parcel 2 has no drag to share). Both parcels move in x, y and z through a gas that
// flows in x, y and z.
TEST(Refresh, StoredCoefficientsAreTheModels) {
  const double dt = 1e-7, nz = 1447.0, alpha_g = 0.8;
  const double rho = 2.5, mu = 2.4e-5, kappa = 0.03, cp_gas = 1125.0, sound_speed = 410.0;
  const double u_g[3] = {302.4, 20.0, -15.0};
  Dem dem(MPI_COMM_WORLD);
  dem.cmds(preamble(3, 0.05, dt));
  for (const auto& l : parcel(1, 0.0, 0.0, 0.0, 10.0, -5.0)) dem.cmd(l);
  for (const auto& l : parcel(2, 0.01, 0.0, 0.0, -20.0, 7.0)) dem.cmd(l);
  dem.cmds({"set atom 1 vz 8", "set atom 2 vz -3", "group dragged id 1",
            "fix gas all gas/field/prescribed u " + g17(u_g[0]) + " " + g17(u_g[1]) + " " +
                g17(u_g[2]) + " p 308900 T 419 rho " + g17(rho) + " mu " + g17(mu) + " kappa " +
                g17(kappa) + " cp " + g17(cp_gas) + " sound_speed " + g17(sound_speed) +
                " alpha_g " + g17(alpha_g) + " nz " + g17(nz),
            "fix drag dragged gas/drag gas law ling phi_cap 0.3 every 2",
            "fix heat all gas/heat/gunn gas cp 840 T0 293 prandtl gas", "fix integr all nve/sphere",
            "run 0"});
  const double d = 2.0 * kRadius, cbrt_Pr = std::cbrt(mu * cp_gas / kappa);
  const auto& nusselt = cfddem::models::tabulated_gunn_nusselt();
  // Re of a parcel at velocity u (the fixes' formula).
  const auto reynolds = [&](const double* u) {
    const double s[3] = {u_g[0] - u[0], u_g[1] - u[1], u_g[2] - u[2]};
    return rho * std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]) * d / mu;
  };
  // The heat fix's columns (Q Nu G Tg decay) of parcel a for Re.
  const auto expect_heat_coefficients = [&](int a, double Re, const char* when) {
    const double Nu = dem.fix_column("heat", 1)[a], G = dem.fix_column("heat", 2)[a];
    EXPECT_NEAR(Nu, nusselt(alpha_g, Re, cbrt_Pr), 1e-12 * Nu) << when << ", parcel " << a + 1;
    EXPECT_NEAR(G, cfddem::models::heat_conductance(Nu, kappa, d), 1e-14 * G) << when;
    EXPECT_NEAR(dem.fix_column("heat", 4)[a],
                cfddem::models::relaxation_decay(G, kSphereMass * kCpP, dt),
                1e-14 * std::fabs(dem.fix_column("heat", 4)[a]))
        << when;
  };
  std::vector<double> v = dem.velocities();
  for (int a = 0; a < 2; ++a) expect_heat_coefficients(a, reynolds(&v[3 * a]), "set-up");

  for (int step = 1; step <= 3; ++step) {
    const std::string when = "step " + std::to_string(step);
    const std::vector<double> work_before = dem.exchange_column("drag", 3);
    dem.cmd("run 1 pre no post no");
    const std::vector<double> F = fix_vector(dem, "drag", 0);  // zero for parcel 2
    const std::vector<double> u_p = half_kicked(dem, {F}, dt);
    // Parcel 2 feels no force: its velocity is the one it was created with.
    EXPECT_EQ(u_p[3], -20.0);
    EXPECT_EQ(u_p[5], -3.0);
    // The drag's K is the model's at its Re and M; on its refresh steps (even steps, every 2)
    // Re and M belong to the predicted velocity, so only K's relation to them is checked.
    const double Re = dem.fix_column("drag", 3)[0], M = dem.fix_column("drag", 4)[0];
    const double K = dem.fix_column("drag", 5)[0];
    const double Phi =
        cfddem::models::tabulated_drag_factor()(cfddem::models::DragLaw::ling, Re, M);
    const double Psi = cfddem::models::volume_fraction_factor(1.0 - alpha_g, 0.3);
    ASSERT_GT(Psi, 2.0);
    EXPECT_NEAR(K, cfddem::models::stokes_coefficient(mu, d) * Phi * Psi, 1e-14 * K) << when;
    if (step == 1) {  // the set-up's refresh: at the velocity the parcel was created with
      const double v0[3] = {10.0, -5.0, 8.0};
      EXPECT_NEAR(Re, reynolds(v0), 1e-13 * Re);
      const double s[3] = {u_g[0] - v0[0], u_g[1] - v0[1], u_g[2] - v0[2]};
      EXPECT_NEAR(M, std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]) / sound_speed, 1e-14 * M);
    }
    // The exchange of this step: n_z F and n_z F·u_p, all three components.
    const std::vector<double> work = dem.exchange_column("drag", 3);
    const double Fu = F[0] * u_p[0] + F[1] * u_p[1] + F[2] * u_p[2];
    ASSERT_GT(std::fabs(F[2] * u_p[2]), 1e-3 * std::fabs(Fu));
    EXPECT_NEAR(work[0] - work_before[0], nz * Fu, 1e-12 * std::fabs(work[0])) << when;
    // Gunn's Nu at the parcels' own Re.
    expect_heat_coefficients(0, reynolds(&u_p[0]), when.c_str());
    expect_heat_coefficients(1, reynolds(&u_p[3]), when.c_str());
  }
}

// gas/heat/gunn on the same field and group as a gas/drag defined before it takes Re from
// gas/drag, but only on gas/drag's refresh steps (its Re then belongs to this step); on the other
// steps it evaluates Re at the parcel's own current velocity. gas/drag every 2, gas/heat/gunn
// every step, a parcel released from rest into the post-shock gas: Nu at steps 1 to 4 is Gunn's
// at gas/drag's Re on steps 2 and 4, at the parcel's own Re on steps 1 and 3.
TEST(HeatGunn, TakesReFromTheDragOnlyOnItsRefreshSteps) {
  const double dt = 1e-7;
  Dem dem(MPI_COMM_WORLD);
  add_one_parcel_at_rest(dem, dt);
  dem.cmds({kPostShock, "fix drag all gas/drag gas every 2",
            "fix heat all gas/heat/gunn gas cp 840 T0 293", "fix integr all nve/sphere", "run 0"});
  const cfddem::GasAtPoint g = prescribed_gas(dem);
  const auto& nusselt = cfddem::models::tabulated_gunn_nusselt();
  for (int step = 1; step <= 4; ++step) {
    dem.cmd("run 1 pre no post no");
    const std::vector<double> u_p = half_kicked(dem, {fix_vector(dem, "drag", 0)}, dt);
    const double s[3] = {g.u[0] - u_p[0], g.u[1] - u_p[1], g.u[2] - u_p[2]};
    const double own_Re =
        g.rho * std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]) * 2.0 * kRadius / g.mu;
    const double drag_Re = dem.fix_column("drag", 3)[0];
    ASSERT_GT(std::fabs(drag_Re - own_Re), 1e-7 * own_Re) << "step " << step;
    const double Re = step % 2 == 0 ? drag_Re : own_Re;
    const double Nu = dem.fix_column("heat", 1)[0];
    EXPECT_NEAR(Nu, nusselt(g.alpha_g, Re, std::cbrt(0.7)), 1e-12 * Nu) << "step " << step;
  }
}

// With `every N`, gas/drag evaluates K at the velocity predicted for the middle of the N steps it
// acts for: u_p + (N - 1)/2 × (u_p - u_p at the previous refresh)/(steps since then), on the steps
// that are multiples of N (docs/liggghts_fixes.md, "Time stepping"). Checked to round-off through
// Re and M, at steps 10 and 20 of `every 10`, for a parcel released from rest into the
// post-shock gas (its first refresh, at the set-up, is at rest: nothing to extrapolate from).
// The single-parcel test bounds only the error this leaves, which an interval off by one
// (lead N/2 instead of (N - 1)/2) stays within.
TEST(RefreshInterval, CoefficientAtThePredictedMidIntervalVelocity) {
  const double dt = 1e-7;
  const int every = 10;
  Dem dem(MPI_COMM_WORLD);
  add_one_parcel_at_rest(dem, dt);
  dem.cmds({kPostShock, "fix drag all gas/drag gas every " + std::to_string(every),
            "fix integr all nve/sphere", "run 0"});
  const cfddem::GasAtPoint g = prescribed_gas(dem);
  std::vector<double> previous = dem.velocities();  // at the set-up's refresh
  for (const int step : {every, 2 * every}) {
    dem.cmd("run " + std::to_string(every) + " pre no post no");
    const std::vector<double> u_p = half_kicked(dem, {fix_vector(dem, "drag", 0)}, dt);
    double predicted[3];
    for (int k = 0; k < 3; ++k)
      predicted[k] = u_p[k] + (every - 1) / 2.0 * (u_p[k] - previous[k]) / every;
    expect_refreshed_at(dem, g, predicted, "step " + std::to_string(step));
    // The prediction matters at this tolerance: the refresh's own velocity is off by 6e-5 of Re.
    EXPECT_GT(std::fabs(u_p[0] - previous[0]), 0.02) << "step " << step;
    previous = u_p;
  }
}

// With `on_update yes` a refresh after a gas update acts until the end of the run (the coupling
// updates the gas between its runs), so gas/drag predicts u_p for the middle of the run's L steps:
// u_p + (L - 1)/2 × (u_p - u_p at the previous refresh)/(steps since then), whatever `every`
// ("Time stepping"). Gas "updated" before each run of 10 steps, `every 1000 on_update yes`, a
// parcel released from rest into the post-shock gas: Re and M of the refresh at each run's first
// step are those of the predicted velocity, to round-off. The velocity the refresh sees there is
// the one the run ended with, half-kicked by the last step's drag (the only force). The
// single-parcel test bounds only the error, which an interval off by one stays within.
TEST(RefreshInterval, OnUpdateCoefficientAtThePredictedMidRunVelocity) {
  const double dt = 1e-7;
  const int run_steps = 10;
  Dem dem(MPI_COMM_WORLD);
  add_one_parcel_at_rest(dem, dt);
  dem.cmds({kPostShock, "fix drag all gas/drag gas every 1000 on_update yes",
            "fix integr all nve/sphere", "run 0"});
  cfddem::FixGasField* gas = cfddem::FixGasField::find(dem.lmp(), "gas");
  const cfddem::GasAtPoint g = prescribed_state(gas->field());
  std::vector<double> previous = dem.velocities();  // the set-up's refresh, at step 0
  long previous_step = 0;
  for (int run = 1; run <= 3; ++run) {
    const long step = (run - 1) * run_steps + 1;  // the run's first step, where it refreshes
    const std::vector<double> F = fix_vector(dem, "drag", 0);
    std::vector<double> u_p = dem.velocities();
    for (int k = 0; k < 3; ++k) u_p[k] += 0.5 * dt * F[k] / kSphereMass;
    gas->gas_updated();
    dem.cmd("run " + std::to_string(run_steps) + " pre no post no");
    const double since = static_cast<double>(step - previous_step);
    double predicted[3];
    for (int k = 0; k < 3; ++k)
      predicted[k] = u_p[k] + (run_steps - 1) / 2.0 * (u_p[k] - previous[k]) / since;
    expect_refreshed_at(dem, g, predicted, "run " + std::to_string(run));
    // Half a step's change of u_p (the difference an interval off by one makes) is ~7e-6 of Re.
    EXPECT_GT(std::fabs(u_p[0] - previous[0]) / since, 1e-3) << "run " << run;
    previous = u_p;
    previous_step = step;
  }
}

// A gas field redefined between runs: the refresh at the set-up evaluates K (and Re, M) at the
// parcel's own velocity, not at one extrapolated from its change over the previous interval,
// which the old gas caused ("Time stepping"). `every 10`, 15 steps in the post-shock gas, then a
// gas at 200 m/s: Re and M at the set-up are those of the current u_p, to round-off.
TEST(RefreshInterval, RedefinedFieldIsEvaluatedAtTheParcelsOwnVelocity) {
  Dem dem(MPI_COMM_WORLD);
  add_one_parcel_at_rest(dem, 1e-7);
  dem.cmds({kPostShock, "fix drag all gas/drag gas every 10", "fix integr all nve/sphere", "run 15",
            "fix gas all gas/field/prescribed u 200 0 0 p 308900 T 419", "run 0"});
  const cfddem::GasAtPoint g = prescribed_gas(dem);
  ASSERT_EQ(g.u[0], 200.0);
  const std::vector<double> v = dem.velocities();
  ASSERT_GT(v[0], 0.05);  // accelerated since the refresh at step 10: there is a change to misuse
  expect_refreshed_at(dem, g, v.data(), "at the set-up");
}

// gas/drag reports a parcel whose explicit drag is unstable, dt K/m_p >= 2 (the coupling stops
// the run with it), and only then. Stokes drag without Ψ, K = 3 pi mu d, on parcels so light
// that dt K/m_p is 2.02 or 1.98.
TEST(DragStability, ReportedFromTwoOn) {
  for (const double number : {2.02, 1.98}) {
    const double dt = 1e-7, mu = 1.8e-5, d = 2.0 * kRadius;
    const double K = 3.0 * kPi * mu * d, volume = kPi / 6.0 * d * d * d;
    const double density = dt * K / (number * volume);
    Dem dem(MPI_COMM_WORLD);
    add_one_parcel_at_rest(dem, dt);
    dem.cmds({"set atom 1 density " + g17(density), "set atom 1 mass " + g17(density * volume),
              "fix gas all gas/field/prescribed u 10 0 0 p 1e5 T 300 mu " + g17(mu),
              "fix drag all gas/drag gas law stokes volume_fraction off",
              "fix integr all nve/sphere", "run 0"});
    auto* drag = dynamic_cast<cfddem::FixGasDrag*>(cfddem::FixGasExchange::find(dem.lmp(), "drag"));
    ASSERT_NE(drag, nullptr);
    EXPECT_EQ(drag->instability().found, number >= 2.0) << "dt K/m_p = " << number;
    if (number >= 2.0) {
      EXPECT_NEAR(drag->instability().stability_number, number, 1e-12);
      EXPECT_EQ(drag->instability().tag, 1);
    }
  }
}

// Of several unstable parcels in one block, the report names the worst, with its dt K/m_p: the
// parcel whose drag diverges fastest, where the coupling tells the user to look. Stokes drag
// without Ψ on two light parcels side by side, dt K/m_p = 2.5 (parcel 1) and 3.0 (parcel 2).
TEST(DragStability, ReportNamesTheMostUnstableParcel) {
  const double dt = 1e-7, mu = 1.8e-5, d = 2.0 * kRadius;
  const double K = 3.0 * kPi * mu * d, volume = kPi / 6.0 * d * d * d;
  const double numbers[2] = {2.5, 3.0};
  Dem dem(MPI_COMM_WORLD);
  dem.cmds(preamble(3, 0.05, dt));
  for (int a = 0; a < 2; ++a) {
    const std::string t = std::to_string(a + 1);
    const double density = dt * K / (numbers[a] * volume);
    for (const auto& l : parcel(a + 1, 0.01 * a, 0.0, 0.0, 0.0, 0.0)) dem.cmd(l);
    dem.cmds({"set atom " + t + " density " + g17(density),
              "set atom " + t + " mass " + g17(density * volume)});
  }
  dem.cmds({"fix gas all gas/field/prescribed u 10 0 0 p 1e5 T 300 mu " + g17(mu),
            "fix drag all gas/drag gas law stokes volume_fraction off", "fix integr all nve/sphere",
            "run 0"});
  auto* drag = dynamic_cast<cfddem::FixGasDrag*>(cfddem::FixGasExchange::find(dem.lmp(), "drag"));
  ASSERT_NE(drag, nullptr);
  ASSERT_TRUE(drag->instability().found);
  EXPECT_EQ(drag->instability().tag, 2);
  EXPECT_NEAR(drag->instability().stability_number, 3.0, 1e-12);
  EXPECT_NEAR(drag->instability().x[0], 0.01, 1e-15);
}

// ---- 2 MPI ranks ------------------------------------------------------------------------------

namespace {

// Twelve parcels crossing the rank boundary at x = 0, two head-on pairs among them, every fix
// on, coefficients refreshed every `every` steps. Returns per tag: x, v, T, drag exchange, pgrad
// exchange, heat exchange. `migrated` counts parcels whose owning rank changed during the runs.
std::vector<double> parallel_scenario(MPI_Comm comm, int every, int* migrated) {
  const std::string every_kw = " every " + std::to_string(every);
  Dem dem(comm);
  auto setup = preamble(3, 0.01, 1e-7);
  setup.insert(setup.begin() + 7, "processors * 1 1");  // split along x, before create_box
  dem.cmds(setup);
  int tag = 0;
  for (int i = 0; i < 8; ++i) {
    const double x = -0.008 + 0.002 * i, y = -0.006 + 0.0015 * i;
    for (const auto& l : parcel(++tag, x, y, 0.001 * (i % 3), 40.0 - 10.0 * i, 5.0)) dem.cmd(l);
  }
  // Head-on pairs right at the rank boundary.
  for (const auto& l : parcel(++tag, -0.00046, 0.008, 0.0, 1.0, 0.0)) dem.cmd(l);
  for (const auto& l : parcel(++tag, 0.00046, 0.008, 0.0, -1.0, 0.0)) dem.cmd(l);
  for (const auto& l : parcel(++tag, -0.00048, -0.008, 0.003, 2.0, 0.0)) dem.cmd(l);
  for (const auto& l : parcel(++tag, 0.00048, -0.008, 0.003, -2.0, 0.0)) dem.cmd(l);
  dem.cmds(
      {"fix gas all gas/field/prescribed u 302.4 0 0 p 308900 T 419 grad_p -1e5 3e4 0 "
       "alpha_g 0.9 nz 1447",
       "fix drag all gas/drag gas" + every_kw, "fix pg all gas/pressure_gradient gas" + every_kw,
       "fix heat all gas/heat/gunn gas cp 840 T0 293" + every_kw, "fix integr all nve/sphere",
       "run 0"});
  int me = 0;
  MPI_Comm_rank(comm, &me);
  auto owners = [&dem, me]() { return dem.by_tag(1, [me](int, double* r) { *r = me; }); };
  const auto owner_before = owners();
  dem.cmds({"run 1500", "run 1500 pre no post no"});
  const auto owner_after = owners();
  *migrated = 0;
  for (std::size_t k = 0; k < owner_before.size(); ++k)
    *migrated += owner_before[k] != owner_after[k];
  std::vector<double> out;
  auto append = [&out](const std::vector<double>& a) { out.insert(out.end(), a.begin(), a.end()); };
  append(dem.positions());
  append(dem.velocities());
  append(dem.temperatures("heat"));
  for (int k = 0; k < 4; ++k) append(dem.exchange_column("drag", k));
  for (int k = 0; k < 4; ++k) append(dem.exchange_column("pg", k));
  append(dem.exchange_column("heat", 0));
  return out;
}

}  // namespace

// every 1, and every 10: then the drag's refresh state (the velocity at the last refresh, for the
// mid-interval prediction) must migrate with the parcels too.
class TwoRanks : public ::testing::TestWithParam<int> {};

TEST_P(TwoRanks, SameResultsAsOneRank) {
  const int every = GetParam();
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (size != 2) GTEST_SKIP() << "run under mpirun -np 2 (ctest: fixes.mpi_two_ranks)";
  int migrated = 0, unused = 0;
  const auto two = parallel_scenario(MPI_COMM_WORLD, every, &migrated);
  EXPECT_GT(migrated, 0) << "no parcel changed rank: the scenario does not test migration";
  int worst_index = -1;
  double worst = 0.0;
  if (rank == 0) {
    const auto one = parallel_scenario(MPI_COMM_SELF, every, &unused);
    ASSERT_EQ(one.size(), two.size());
    for (std::size_t k = 0; k < one.size(); ++k) {
      const double diff = std::fabs(one[k] - two[k]) / std::max(1e-30, std::fabs(one[k]) + 1e-12);
      if (diff > worst) {
        worst = diff;
        worst_index = static_cast<int>(k);
      }
    }
  }
  MPI_Bcast(&worst, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  MPI_Bcast(&worst_index, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (rank == 0)
    std::printf(
        "every %d: %d parcels changed rank; largest relative 1-rank/2-rank difference: %.3g\n",
        every, migrated, worst);
  // Contact forces are summed in a rank-dependent order: round-off only.
  EXPECT_LT(worst, 1e-9) << "largest relative difference at value " << worst_index;
}

INSTANTIATE_TEST_SUITE_P(RefreshInterval, TwoRanks, ::testing::Values(1, 10));

// The global sums (thermo f_ID[k], compute_vector) are one collective sum over the ranks; after a
// parcel on one rank is deleted between runs, every rank must sum again, also the ranks whose
// parcels did not change (keyed on the global parcel count): the sum is then the remaining
// parcels' exchange, on every rank. Parcel 1 alone on rank 0, parcels 2 and 3 on rank 1.
TEST(GlobalSumsTwoRanks, FollowAParcelDeletedOnOneRank) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size != 2) GTEST_SKIP() << "run under mpirun -np 2 (ctest: fixes.mpi_two_ranks)";
  Dem dem(MPI_COMM_WORLD);
  auto setup = preamble(3, 0.01, 1e-7);
  setup.insert(setup.begin() + 7, "processors * 1 1");  // split along x, before create_box
  dem.cmds(setup);
  for (const auto& l : parcel(1, -0.005, 0.0, 0.0, 0.0, 0.0)) dem.cmd(l);
  for (const auto& l : parcel(2, 0.004, 0.0, 0.0, 10.0, 0.0)) dem.cmd(l);
  for (const auto& l : parcel(3, 0.006, 0.003, 0.0, -5.0, 0.0)) dem.cmd(l);
  dem.cmds({std::string(kPostShock) + " nz 1447", "fix drag all gas/drag gas",
            "fix integr all nve/sphere", "run 10"});
  int me = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  const std::vector<double> owner = dem.by_tag(1, [me](int, double* r) { *r = me; });
  ASSERT_EQ(owner, (std::vector<double>{0.0, 1.0, 1.0}));
  auto* drag = cfddem::FixGasExchange::find(dem.lmp(), "drag");
  const std::vector<double> before = dem.exchange_column("drag", 0);
  EXPECT_DOUBLE_EQ(drag->compute_vector(0), before[0] + before[1] + before[2]);
  ASSERT_GT(before[0], 0.1 * (before[0] + before[1] + before[2]));  // parcel 1's share counts
  dem.cmds({"group first id 1", "delete_atoms group first compress no"});
  ASSERT_EQ(dem.lmp()->atom->natoms, 2);
  EXPECT_DOUBLE_EQ(drag->compute_vector(0), before[1] + before[2]);
}

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int result = RUN_ALL_TESTS();
  MPI_Finalize();
  return result;
}
