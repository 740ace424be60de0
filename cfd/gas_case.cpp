#include "cfd/gas_case.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>

#include "cfd/format.hpp"
#include "cfd/grid.hpp"
#include "cfd/shock_relations.hpp"

namespace cfd {

double PorosityBox::inside(double s, double lo, double hi) const {
  if (edge_width <= 0.0) return (s >= lo && s <= hi) ? 1.0 : 0.0;
  return 0.25 * (1.0 + std::tanh((s - lo) / edge_width)) * (1.0 + std::tanh((hi - s) / edge_width));
}

double PorosityBox::alpha_at(double x, double y) const {
  // alpha_g s + (1 - s), not 1 - (1 - alpha_g) s: inside the box (s = 1) exactly alpha_g, also
  // for an alpha_g below the round-off of 1.
  const double s = inside(x, x_min, x_max) * inside(y, y_min, y_max);
  return alpha_g * s + (1.0 - s);
}

double GasCase::alpha_g_at(double x, double y) const {
  double alpha = 1.0;
  for (const auto& box : porosity) alpha *= box.alpha_at(x, y);
  return alpha;
}

GasModel read_gas_model(const CaseFile& file) {
  const std::string model = file.get_choice(
      "gas.model", {"calorically_perfect", "thermally_perfect"}, "calorically_perfect");
  if (model == "thermally_perfect") {
    if (file.has("gas.gamma") || file.has("gas.R"))
      file.fail(
          file.has("gas.gamma") ? "gas.gamma" : "gas.R",
          "only a calorically perfect gas takes gamma and R (thermally perfect air has its own)");
    return ThermallyPerfectAir{};
  }
  CaloricallyPerfectGas gas;  // air by default
  gas.gamma = file.get_double("gas.gamma", gas.gamma);
  gas.R = file.get_positive("gas.R", gas.R);
  if (!(gas.gamma > 1.0)) file.fail("gas.gamma", "must be > 1");
  return gas;
}

namespace {

// Outside its fitted range thermally perfect air's cp(T) is extrapolated (cv < 0 near 9950 K,
// cfd/gas_model.hpp): a state there is bad input, not a run to make. `what` names the state.
void check_temperature_range(const CaseFile& file, const std::string& key, const GasModel& gas,
                             const std::string& what, double T) {
  if (!std::holds_alternative<ThermallyPerfectAir>(gas)) return;
  constexpr double T_min = ThermallyPerfectAir::kMinFittedTemperature;
  constexpr double T_max = ThermallyPerfectAir::kMaxFittedTemperature;
  if (!(T >= T_min && T <= T_max))
    file.fail(key, what + " T = " + format_number(T) +
                       " K lies outside thermally perfect air's range " + format_number(T_min) +
                       "-" + format_number(T_max) +
                       " K (where its NASA-7 polynomials were fitted)");
}

// A velocity beyond ~1e154 made rho (e + |u|^2 / 2) overflow, and one beyond ~1e102 the energy
// flux u (E + p): the run then stopped on a zero time step or a NaN, naming no key. The error
// names `key`, or with `velocity_keys` its faster velocity key.u or key.v when the internal
// energy is finite; `what` names the state ("the state's").
void require_finite_energy(const CaseFile& file, const std::string& key, const GasModel& gas,
                           const GasPrimitive& state, bool velocity_keys, const std::string& what) {
  const double R = std::visit([](const auto& g) { return g.gas_constant(); }, gas);
  const double e =
      std::visit([&](const auto& g) { return g.internal_energy(state.p / (state.rho * R)); }, gas);
  const double E = state.rho * (e + 0.5 * (state.u * state.u + state.v * state.v));
  const std::string culprit = !velocity_keys || !std::isfinite(state.rho * e) ? key
                              : std::abs(state.u) >= std::abs(state.v)        ? key + ".u"
                                                                              : key + ".v";
  if (!std::isfinite(E))
    file.fail(culprit, what + " energy rho (e + (u^2 + v^2) / 2), " + format_number(E) +
                           ", is not a finite number");
  const double energy_flux = std::max(std::abs(state.u), std::abs(state.v)) * (E + state.p);
  if (!std::isfinite(energy_flux))
    file.fail(culprit, what + " energy flux max(|u|, |v|) (E + p), " + format_number(energy_flux) +
                           ", is not a finite number");
}

}  // namespace

GasPrimitive read_gas_state(const CaseFile& file, const std::string& key, const GasModel& gas) {
  if (!file.has(key))
    file.fail(key, "missing (required): a state table {p, T, u, v} or {rho, p, ...}");
  const double R = std::visit([](const auto& g) { return g.gas_constant(); }, gas);
  const bool has_rho = file.has(key + ".rho"), has_p = file.has(key + ".p"),
             has_T = file.has(key + ".T");
  if (has_rho + has_p + has_T != 2) file.fail(key, "give exactly two of rho, p and T");
  GasPrimitive state;
  const double rho = has_rho ? file.get_positive(key + ".rho") : 0.0;
  const double p = has_p ? file.get_positive(key + ".p") : 0.0;
  const double T = has_T ? file.get_positive(key + ".T") : 0.0;
  state.rho = has_rho ? rho : p / (R * T);
  state.p = has_p ? p : rho * R * T;
  // The third of rho, p and T follows from the two given; it may still over- or underflow.
  const auto derived = [&](const char* name, double value) {
    if (!(value > 0.0 && std::isfinite(value)))
      file.fail(key, std::string("the ") + name + " the state's other two values give, " +
                         format_number(value) + ", is not a finite positive number");
  };
  if (!has_rho) derived("rho = p / (R T)", state.rho);
  if (!has_p) derived("p = rho R T", state.p);
  if (!has_T) derived("T = p / (rho R)", state.p / (state.rho * R));
  check_temperature_range(file, key, gas, "the state's", has_T ? T : state.p / (state.rho * R));
  state.u = file.get_double(key + ".u", 0.0);
  state.v = file.get_double(key + ".v", 0.0);
  require_finite_energy(file, key, gas, state, true, "the state's");
  return state;
}

namespace {

Grid read_grid(const CaseFile& file) {
  // Cell indices are int: the cells with their ghost layers must be countable in one.
  constexpr long kMaxCells = std::numeric_limits<int>::max();
  const long nx = file.get_int("grid.nx"), ny = file.get_int("grid.ny", 1);
  if (nx < kGhostLayers || nx > kMaxCells)
    file.fail("grid.nx",
              "must be in [" + std::to_string(kGhostLayers) + ", 2^31), got " + std::to_string(nx));
  if (ny < 1 || ny > kMaxCells)
    file.fail("grid.ny", "must be in [1, 2^31), got " + std::to_string(ny));
  if ((nx + 2 * kGhostLayers) > kMaxCells / (ny + 2 * kGhostLayers))
    file.fail(ny > 1 ? "grid.ny" : "grid.nx",
              "grid.nx x grid.ny = " + std::to_string(nx) + " x " + std::to_string(ny) +
                  " cells is more than the solver can index (2^31 with ghost cells)");
  Grid grid;
  grid.nx = static_cast<int>(nx);
  grid.ny = static_cast<int>(ny);
  grid.x_min = file.get_double("grid.x_min");
  grid.x_max = file.get_double("grid.x_max");
  grid.y_min = file.get_double("grid.y_min", 0.0);
  // A 1-D run's height is one dx by default; a 2-D run must say how high it is.
  grid.y_max =
      grid.ny > 1 ? file.get_double("grid.y_max")
                  : file.get_double("grid.y_max", grid.y_min + (grid.x_max - grid.x_min) / grid.nx);
  if (!std::isfinite(grid.x_min)) file.fail("grid.x_min", "must be finite");
  if (!std::isfinite(grid.y_min)) file.fail("grid.y_min", "must be finite");
  if (!(grid.x_max > grid.x_min && std::isfinite(grid.x_max - grid.x_min)))
    file.fail("grid.x_max", "must be finite and > grid.x_min");
  if (!(grid.y_max > grid.y_min && std::isfinite(grid.y_max - grid.y_min))) {
    if (!file.has("grid.y_max"))  // a 1-D run's default height: the cell size underflowed
      file.fail("grid.x_max", "the cell size (grid.x_max - grid.x_min) / grid.nx = " +
                                  format_number((grid.x_max - grid.x_min) / grid.nx) +
                                  " m, a 1-D run's default height, is not a positive number");
    file.fail("grid.y_max", "must be finite and > grid.y_min");
  }
  return grid;
}

// The scheme of table `schemes` that `key` names (by default `fallback`'s).
template <typename Enum, std::size_t N>
Enum read_scheme(const CaseFile& file, const std::string& key, const SchemeName<Enum> (&schemes)[N],
                 Enum fallback) {
  std::vector<std::string> names;
  std::string fallback_name;
  for (const auto& scheme : schemes) {
    names.emplace_back(scheme.name);
    if (scheme.value == fallback) fallback_name = scheme.name;
  }
  const std::string chosen = file.get_choice(key, names, fallback_name);
  for (const auto& scheme : schemes)
    if (chosen == scheme.name) return scheme.value;
  return fallback;  // get_choice accepts only the names
}

Numerics read_numerics(const CaseFile& file, std::vector<std::string>& warnings) {
  Numerics numerics;
  numerics.flux = read_scheme(file, "numerics.flux", kFluxSchemes, Numerics{}.flux);
  const std::string reconstruction =
      file.get_choice("numerics.reconstruction", {"muscl", "first_order"}, "muscl");
  const std::string limiter = file.get_choice("numerics.limiter", {"minmod", "van_leer"}, "minmod");
  numerics.reconstruction = reconstruction == "first_order" ? Reconstruction::first_order
                            : limiter == "minmod"           ? Reconstruction::muscl_minmod
                                                            : Reconstruction::muscl_van_leer;
  numerics.kappa = file.get_double("numerics.kappa", Numerics{}.kappa);
  if (!(numerics.kappa >= -1.0 && numerics.kappa < 1.0))
    file.fail("numerics.kappa", "must be in [-1, 1)");
  const auto ignored = [&](const std::string& key, const std::string& why) {
    if (file.has(key)) warnings.push_back(file.name() + ": key '" + key + "': ignored, " + why);
  };
  if (numerics.reconstruction == Reconstruction::first_order) {
    ignored("numerics.limiter", "first_order reconstruction has no limiter");
    ignored("numerics.kappa", "first_order reconstruction has no kappa");
  } else if (numerics.reconstruction == Reconstruction::muscl_van_leer) {
    ignored("numerics.kappa", "kappa is the MUSCL-minmod parameter (van_leer has none)");
  }
  numerics.time_integrator =
      read_scheme(file, "numerics.time_integrator", kTimeIntegrators, Numerics{}.time_integrator);
  numerics.cfl = file.get_double("numerics.cfl", Numerics{}.cfl);
  // Below 1e-4 a run would take 10^4 times its normal number of steps: a typo, not a choice.
  if (!(numerics.cfl >= 1e-4 && numerics.cfl <= 1.0))
    file.fail("numerics.cfl", "must be in [1e-4, 1], got " + format_number(numerics.cfl));
  // On the scheme map's problems (docs/schemes.md) forward Euler with MUSCL oscillates or fails
  // beyond CFL 0.2-0.6 depending on flux and problem, 0.2 for the worst; RK3 runs them all to 1.
  constexpr double kEulerMusclCfl = 0.2;
  if (numerics.time_integrator == TimeIntegrator::euler &&
      numerics.reconstruction != Reconstruction::first_order && numerics.cfl > kEulerMusclCfl)
    warnings.push_back(file.name() + ": key 'numerics.cfl': " + format_number(numerics.cfl) +
                       " with time_integrator = euler and MUSCL reconstruction, which the scheme "
                       "map found stable only up to CFL 0.2-0.6 (docs/schemes.md); rk3 up to 1");
  return numerics;
}

// Its post-shock state, moving towards +x (or -x if `leftward`).
GasPrimitive post_shock_primitive(const NormalShock& shock, bool leftward) {
  return GasPrimitive{shock.post.rho, leftward ? -shock.post.u : shock.post.u, 0.0, shock.post.p};
}

// The shock of Mach `mach` (read from `mach_key`) into gas at rest at p1, T1, moving towards +x;
// a Mach number the Rankine-Hugoniot solution cannot be found for is an error naming that key.
NormalShock shock_of(const CaseFile& file, const std::string& mach_key, const GasModel& gas,
                     double mach, double p1, double T1) {
  NormalShock shock{};
  try {
    shock = std::visit([&](const auto& g) { return moving_normal_shock(g, mach, p1, T1); }, gas);
  } catch (const std::exception& error) {
    // Thermally perfect air's iteration fails where the post-shock T runs into the extrapolated
    // cp(T) far beyond the fitted range: say so, and from which Mach number on (bisection on
    // the shocks below, whose iterations converge).
    if (const auto* air = std::get_if<ThermallyPerfectAir>(&gas)) {
      constexpr double T_max = ThermallyPerfectAir::kMaxFittedTemperature;
      const auto beyond_range = [&](double m) {
        try {
          return !(moving_normal_shock(*air, m, p1, T1).post.T <= T_max);
        } catch (const std::exception&) {
          return true;
        }
      };
      if (beyond_range(mach)) {
        double below = 1.0, above = mach;
        while (above - below > 1e-3 * above) {
          const double middle = 0.5 * (below + above);
          (beyond_range(middle) ? above : below) = middle;
        }
        file.fail(mach_key,
                  "no shock with this Mach number: behind it T would exceed thermally "
                  "perfect air's range (up to " +
                      format_number(T_max) +
                      " K, where its NASA-7 polynomials were fitted), which it does "
                      "from Mach " +
                      format_number(std::round(100.0 * below) / 100.0) +
                      " on for this ambient state");
      }
    }
    file.fail(mach_key, "no shock with this Mach number and ambient state for the gas model (" +
                            std::string(error.what()) + ")");
  }
  // An ambient p or T near the ends of the doubles' range (T = 1e308 K) gives inf or NaN
  // behind the shock, which the run met only as an unphysical first cell.
  const ShockState& post = shock.post;
  if (!(post.rho > 0.0 && post.p > 0.0 && std::isfinite(post.rho) && std::isfinite(post.u) &&
        std::isfinite(post.p) && std::isfinite(shock.shock_speed)))
    file.fail(mach_key, "the post-shock state into this ambient gas (p = " + format_number(p1) +
                            " Pa, T = " + format_number(T1) +
                            " K) is not finite and positive (rho = " + format_number(post.rho) +
                            ", u = " + format_number(post.u) + ", p = " + format_number(post.p) +
                            "): the ambient state is beyond what the shock relations can take");
  require_finite_energy(file, mach_key, gas, post_shock_primitive(shock, false), false,
                        "the post-shock state's");
  return shock;
}

double read_mach(const CaseFile& file, const std::string& key) {
  const double mach = file.get_double(key);
  if (!(mach > 1.0)) file.fail(key, "a shock needs Mach > 1, got " + format_number(mach));
  return mach;
}

BoundaryCondition read_boundary(const CaseFile& file, int side, const GasModel& gas) {
  const std::string key = std::string("boundary.") + side_name(side);
  const std::string type = file.get_choice(
      key + ".type", {"wall", "inflow", "shock_inflow", "outflow", "periodic"}, "wall");
  BoundaryCondition bc;
  if (type == "wall") bc.type = BoundaryType::wall;
  if (type == "outflow") bc.type = BoundaryType::outflow;
  if (type == "periodic") bc.type = BoundaryType::periodic;
  if (type == "inflow") {
    bc.type = BoundaryType::inflow;
    bc.state = read_gas_state(file, key + ".state", gas);
  }
  if (type == "shock_inflow") {
    if (side != kXMin && side != kXMax) file.fail(key + ".type", "shock_inflow is for the x sides");
    bc.type = BoundaryType::inflow;
    const double T_ambient = file.get_positive(key + ".T_ambient");
    check_temperature_range(file, key + ".T_ambient", gas, "the ambient", T_ambient);
    const NormalShock shock = shock_of(file, key + ".mach", gas, read_mach(file, key + ".mach"),
                                       file.get_positive(key + ".p_ambient"), T_ambient);
    check_temperature_range(file, key + ".mach", gas, "the post-shock", shock.post.T);
    bc.state = post_shock_primitive(shock, side == kXMax);
  }
  return bc;
}

std::function<GasPrimitive(double, double)> read_initial_state(const CaseFile& file,
                                                               const GasModel& gas,
                                                               const Grid& grid, double& t_impact) {
  const std::string type =
      file.get_choice("initial.type", {"uniform", "riemann", "shock"}, "uniform");
  if (type == "uniform") {
    const GasPrimitive state = read_gas_state(file, "initial.state", gas);
    return [state](double, double) { return state; };
  }
  if (type == "riemann") {
    const GasPrimitive left = read_gas_state(file, "initial.left", gas);
    const GasPrimitive right = read_gas_state(file, "initial.right", gas);
    const double x_split = file.get_double("initial.x_split");
    // Outside the domain one of the two states is in no cell: not a Riemann problem.
    if (!(x_split > grid.x_min && x_split < grid.x_max))
      file.fail("initial.x_split", "lies outside the domain (grid.x_min, grid.x_max) = (" +
                                       format_number(grid.x_min) + ", " +
                                       format_number(grid.x_max) + ")");
    // Cells take the state at their centre: with none on one side that state is in no cell.
    const double first_centre = grid.x_centre(0), last_centre = grid.x_centre(grid.nx - 1);
    if (!(first_centre < x_split && last_centre >= x_split))
      file.fail("initial.x_split", "has no cell centre on its " +
                                       std::string(first_centre < x_split ? "right" : "left") +
                                       " (the centres run from " + format_number(first_centre) +
                                       " to " + format_number(last_centre) +
                                       " m): that side's state would be in no cell");
    return [=](double x, double) { return x < x_split ? left : right; };
  }
  // A shock moving towards +x through gas at rest: post-shock state behind it (x < x_shock).
  const double mach = read_mach(file, "initial.mach");
  const double x_shock = file.get_double("initial.x_shock");
  // Outside the domain the shock is in no cell, and t_impact, measured from x_shock, would be
  // that of a shock the run does not have.
  if (!(x_shock >= grid.x_min && x_shock <= grid.x_max))
    file.fail("initial.x_shock", "lies outside the domain [grid.x_min, grid.x_max] = [" +
                                     format_number(grid.x_min) + ", " + format_number(grid.x_max) +
                                     "]");
  const GasPrimitive ambient = read_gas_state(file, "initial.ambient", gas);
  if (ambient.u != 0.0 || ambient.v != 0.0)
    file.fail("initial.ambient", "the gas ahead of the shock must be at rest");
  const double T1 =
      std::visit([&](const auto& g) { return temperature(g, ambient.rho, ambient.p); }, gas);
  const NormalShock shock = shock_of(file, "initial.mach", gas, mach, ambient.p, T1);
  check_temperature_range(file, "initial.mach", gas, "the post-shock", shock.post.T);
  const GasPrimitive post = post_shock_primitive(shock, false);
  if (file.has("initial.impact_x")) {
    const double impact_x = file.get_double("initial.impact_x");
    if (!(impact_x > x_shock))
      file.fail("initial.impact_x", "must lie ahead of (> ) initial.x_shock");
    // Beyond the domain the shock never arrives: t_impact, and every time after it, would be
    // that of a shock no longer in the run.
    if (!(impact_x >= grid.x_min && impact_x <= grid.x_max))
      file.fail("initial.impact_x", "lies outside the domain [grid.x_min, grid.x_max] = [" +
                                        format_number(grid.x_min) + ", " +
                                        format_number(grid.x_max) + "]");
    t_impact = (impact_x - x_shock) / shock.shock_speed;
  }
  return [=](double x, double) { return x < x_shock ? post : ambient; };
}

}  // namespace

namespace {

// Whether one of the n cell centres centre(0) ... centre(n - 1) (spaced d from origin) lies in
// [lo, hi], as PorosityBox::alpha_at tests a sharp box.
template <typename Centre>
bool has_centre_within(double lo, double hi, int n, double origin, double d, Centre centre) {
  const double nearest = std::ceil((lo - origin) / d - 0.5);  // round-off: its neighbours too
  const int first = static_cast<int>(std::clamp(nearest, 0.0, static_cast<double>(n)));
  for (int i = std::max(first - 1, 0); i <= std::min(first + 1, n - 1); ++i)
    if (centre(i) >= lo && centre(i) <= hi) return true;
  return false;
}

// An initial shock is meant to be fed by its own post-shock state through the x_min side (the
// paper's scene); an inflow there that differs (a Mach or ambient typed twice, differently)
// starts a second wave at x_min. Legal, but said.
void warn_if_inflow_is_not_the_shock(const CaseFile& file, const GasSolverConfig& config,
                                     const std::function<GasPrimitive(double, double)>& initial,
                                     std::vector<std::string>& warnings) {
  const BoundaryCondition& inflow = config.boundary[kXMin];
  if (file.get_string("initial.type", "uniform") != "shock" || inflow.type != BoundaryType::inflow)
    return;
  // The state behind the shock (left of any x_shock, also one at x_min).
  const GasPrimitive post = initial(-std::numeric_limits<double>::infinity(), config.grid.y_min);
  const auto differs = [](double a, double b) { return std::abs(a - b) > 1e-9 * std::abs(b); };
  if (!differs(inflow.state.rho, post.rho) && !differs(inflow.state.u, post.u) &&
      !differs(inflow.state.p, post.p) && inflow.state.v == post.v)
    return;
  warnings.push_back(
      file.name() + ": key 'boundary.x_min': its inflow state (rho = " +
      format_number(inflow.state.rho) + " kg/m^3, u = " + format_number(inflow.state.u) +
      " m/s, p = " + format_number(inflow.state.p) +
      " Pa) is not the initial shock's post-shock state (rho = " + format_number(post.rho) +
      ", u = " + format_number(post.u) + ", p = " + format_number(post.p) +
      "), so a second wave starts at x_min; for the shock alone give the boundary the same mach "
      "and ambient state as [initial]");
}

}  // namespace

GasCase read_gas_case(const CaseFile& file) {
  GasCase gas_case;
  GasSolverConfig& config = gas_case.solver;
  config.grid = read_grid(file);
  config.gas = read_gas_model(file);
  config.numerics = read_numerics(file, gas_case.warnings);
  for (int side = 0; side < 4; ++side)
    config.boundary[side] = read_boundary(file, side, config.gas);
  // A single row has no y faces (GasSolver skips them): an inflow there would be ignored.
  if (config.grid.is_1d())
    for (int side : {kYMin, kYMax})
      if (config.boundary[side].type == BoundaryType::inflow)
        file.fail(std::string("boundary.") + side_name(side) + ".type",
                  "a 1-D run (grid.ny = 1) has no flux through its y sides: an inflow there "
                  "would be ignored");
  for (int axis = 0; axis < 2; ++axis)
    if ((config.boundary[2 * axis].type == BoundaryType::periodic) !=
        (config.boundary[2 * axis + 1].type == BoundaryType::periodic))
      file.fail(std::string("boundary.") + side_name(2 * axis + 1) + ".type",
                "periodic must be set on both opposite sides");
  gas_case.initial_state = read_initial_state(file, config.gas, config.grid, gas_case.t_impact);
  warn_if_inflow_is_not_the_shock(file, config, gas_case.initial_state, gas_case.warnings);
  if (file.has("parallel.x_cuts")) config.x_cuts = file.get_double_array("parallel.x_cuts");
  for (size_t k = 0; k < config.x_cuts.size(); ++k)
    if (!(config.x_cuts[k] > config.grid.x_min && config.x_cuts[k] < config.grid.x_max) ||
        (k > 0 && !(config.x_cuts[k] > config.x_cuts[k - 1])))
      file.fail("parallel.x_cuts", "cuts must increase strictly inside (grid.x_min, grid.x_max)");
  int ranks = 1, mpi_running = 0;
  MPI_Initialized(&mpi_running);
  if (mpi_running) MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  // The slabs the solver will cut (identically on every rank): a rank left without room for the
  // stencil is the case file's error, named with its key.
  try {
    decompose(config.grid, ranks, config.x_cuts);
  } catch (const std::invalid_argument& error) {
    file.fail(ranks > 1 && !config.x_cuts.empty() ? "parallel.x_cuts" : "grid.nx", error.what());
  }
  for (size_t k = 0; k < file.array_size("porosity"); ++k) {
    const std::string key = "porosity[" + std::to_string(k) + "]";
    PorosityBox box;
    box.x_min = file.get_double(key + ".x_min");
    box.x_max = file.get_double(key + ".x_max");
    box.y_min = file.get_double(key + ".y_min", config.grid.y_min);
    box.y_max = file.get_double(key + ".y_max", config.grid.y_max);
    box.alpha_g = file.get_double(key + ".alpha_g");
    box.edge_width = file.get_double(key + ".edge_width", 0.0);
    if (!(box.alpha_g > 0.0 && box.alpha_g <= 1.0))
      file.fail(key + ".alpha_g", "must be in (0, 1]");
    if (!(box.x_max > box.x_min)) file.fail(key + ".x_max", "must be > x_min");
    if (!(box.y_max > box.y_min)) file.fail(key + ".y_max", "must be > y_min");
    if (box.edge_width < 0.0) file.fail(key + ".edge_width", "must be >= 0");
    // A box beside the domain changes nothing: a typo (a unit, a sign), not a choice.
    const Grid& grid = config.grid;
    if (!(box.x_max > grid.x_min && box.x_min < grid.x_max && box.y_max > grid.y_min &&
          box.y_min < grid.y_max))
      file.fail(key, "the box lies outside the domain [" + format_number(grid.x_min) + ", " +
                         format_number(grid.x_max) + "] x [" + format_number(grid.y_min) + ", " +
                         format_number(grid.y_max) + "]");
    // So does a sharp box between two cell centres (alpha_g is taken at the centres).
    if (box.edge_width == 0.0 &&
        !(has_centre_within(box.x_min, box.x_max, grid.nx, grid.x_min, grid.dx(),
                            [&](int i) { return grid.x_centre(i); }) &&
          has_centre_within(box.y_min, box.y_max, grid.ny, grid.y_min, grid.dy(),
                            [&](int j) { return grid.y_centre(j); })))
      file.fail(key, "the box contains no cell centre of the grid (dx = " +
                         format_number(grid.dx()) + ", dy = " + format_number(grid.dy()) +
                         "): it would change nothing; widen it or give it an edge_width");
    // A smoothed box reaches its alpha_g only where both axes' depth is near 1: an edge as wide
    // as the box, or a narrow box between cell centres with a sub-cell edge, reaches it nowhere.
    if (box.edge_width > 0.0) {
      double deepest_x = 0.0, deepest_y = 0.0;
      for (int i = 0; i < grid.nx; ++i)
        deepest_x = std::max(deepest_x, box.inside(grid.x_centre(i), box.x_min, box.x_max));
      for (int j = 0; j < grid.ny; ++j)
        deepest_y = std::max(deepest_y, box.inside(grid.y_centre(j), box.y_min, box.y_max));
      const double deepest = deepest_x * deepest_y;
      if (deepest < 0.5)
        gas_case.warnings.push_back(
            file.name() + ": key '" + key +
            ".edge_width': with it no cell centre gets even half "
            "of the box's porosity (alpha_g " +
            format_number(box.alpha_g) + "; the lowest is " +
            format_number(box.alpha_g * deepest + 1.0 - deepest) +
            "): the edge is not narrow against the box, or the box lies between cell centres");
    }
    gas_case.porosity.push_back(box);
  }
  // Overlapping boxes multiply, and the product may underflow (two of 1e-200 give 0): the solver
  // then refused alpha_g = 0 naming neither the file nor the boxes. Only a product of all the
  // boxes' alpha_g that small needs the cells looked at.
  constexpr double kSmallest = std::numeric_limits<double>::min();
  double product = 1.0;
  for (const PorosityBox& box : gas_case.porosity) product *= box.alpha_g;
  const Grid& grid = config.grid;
  for (int j = 0; !(product >= kSmallest) && j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      const double x = grid.x_centre(i), y = grid.y_centre(j);
      const double alpha = gas_case.alpha_g_at(x, y);
      if (alpha >= kSmallest) continue;
      std::string boxes, last;
      for (size_t k = 0; k < gas_case.porosity.size(); ++k)
        if (gas_case.porosity[k].alpha_at(x, y) < 1.0) {
          last = "porosity[" + std::to_string(k) + "]";
          boxes += (boxes.empty() ? "" : ", ") + last;
        }
      file.fail(last + ".alpha_g", "alpha_g at the cell centre (" + format_number(x) + ", " +
                                       format_number(y) + "), the product of the alpha_g of " +
                                       boxes + ", is " + format_number(alpha) +
                                       ": it underflows (below " + format_number(kSmallest) + ")");
    }
  return gas_case;
}

}  // namespace cfd
