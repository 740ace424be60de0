#pragma once
// Finite-volume solver of the 2-D Euler equations with a gas volume fraction alpha_g
// (Sugiyama et al., eqs. 1-3):
//   d(a rho)/dt   + div(a rho u)          = 0
//   d(a rho u)/dt + div(a rho u u) + a grad p = f_gp
//   d(a rho E)/dt + div(a (rho E + p) u)  = -p d(a)/dt + s_gp + q_gp
// Conservative variables are stored per unit cell volume; the pressure term a grad p is built from
// the same interface pressures as the flux (see residual()), so gas at rest with uniform p stays at
// rest over any alpha_g field. The grid is split into x-slabs, one per MPI rank.

#include <mpi.h>

#include <array>
#include <functional>
#include <initializer_list>
#include <string>
#include <variant>
#include <vector>

#include "cfd/gas_model.hpp"
#include "cfd/grid.hpp"

namespace cfd {

using GasModel = std::variant<CaloricallyPerfectGas, ThermallyPerfectAir>;

/// A gas state by its primitive variables (SI).
struct GasPrimitive {
  double rho = 0.0, u = 0.0, v = 0.0, p = 0.0;
};

enum class BoundaryType { wall, inflow, outflow, periodic };
/// Sides in the order x_min, x_max, y_min, y_max.
enum Side { kXMin = 0, kXMax = 1, kYMin = 2, kYMax = 3 };
const char* side_name(int side);

/// wall: adiabatic slip wall (mirror); inflow: ghost cells hold `state`; outflow: zero gradient;
/// periodic: wraps to the opposite side (must be set on both).
struct BoundaryCondition {
  BoundaryType type = BoundaryType::wall;
  GasPrimitive state;
};

enum class FluxScheme { slau2, hllc, rusanov };
enum class Reconstruction { first_order, muscl_minmod, muscl_van_leer };
enum class TimeIntegrator { euler, rk3 };

/// The name of each scheme: the case file's numerics.flux and numerics.time_integrator. A
/// reconstruction is named as in the scheme map; the case file gives muscl_minmod as
/// reconstruction = muscl with limiter = minmod.
template <typename Enum>
struct SchemeName {
  const char* name;
  Enum value;
};
inline constexpr SchemeName<FluxScheme> kFluxSchemes[] = {
    {"slau2", FluxScheme::slau2}, {"hllc", FluxScheme::hllc}, {"rusanov", FluxScheme::rusanov}};
inline constexpr SchemeName<Reconstruction> kReconstructions[] = {
    {"first_order", Reconstruction::first_order},
    {"muscl_minmod", Reconstruction::muscl_minmod},
    {"muscl_van_leer", Reconstruction::muscl_van_leer}};
inline constexpr SchemeName<TimeIntegrator> kTimeIntegrators[] = {{"rk3", TimeIntegrator::rk3},
                                                                  {"euler", TimeIntegrator::euler}};

struct Numerics {
  FluxScheme flux = FluxScheme::slau2;
  Reconstruction reconstruction = Reconstruction::muscl_minmod;
  double kappa = 1.0 / 3.0;  // MUSCL-minmod kappa
  TimeIntegrator time_integrator = TimeIntegrator::rk3;
  double cfl = 0.5;
};

struct GasSolverConfig {
  Grid grid;
  GasModel gas = CaloricallyPerfectGas{};
  Numerics numerics;
  std::array<BoundaryCondition, 4> boundary;
  std::vector<double> x_cuts;  // slab boundaries between ranks [m]; empty: even split
};

/// Thrown when a cell's state becomes unphysical; the message gives time, cell and state.
class UnphysicalState : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Sums over the whole domain (all ranks) of the conserved variables times cell volume.
struct ConservedTotals {
  double mass = 0.0, momentum_x = 0.0, momentum_y = 0.0, energy = 0.0;
};

/// Wall seconds spent in the solver's phases.
struct GasTimers {
  double primitives = 0.0, halo = 0.0, fluxes = 0.0, update = 0.0;
};

/// Scratch buffers for one line of faces: reconstructed primitives (rho, u, v, p) on each side,
/// the four flux components and the face weights alpha_f / h.
struct FaceLine {
  std::array<std::vector<double>, 4> left, right, flux;
  std::vector<double> weight;
  void resize(int n) {
    for (int q = 0; q < 4; ++q) left[q].resize(n), right[q].resize(n), flux[q].resize(n);
    weight.resize(n);
  }
};

class GasSolver {
 public:
  GasSolver(GasSolverConfig config, MPI_Comm comm);

  /// Sets alpha_g(x, y) at cell centres (default 1). Only before set_state (std::logic_error
  /// after it: the conserved variables hold alpha_g rho, u, v, E, so a new alpha_g would silently
  /// rescale the gas); during a run alpha_g changes through alpha_g_rate().
  void set_alpha_g(const std::function<double(double x, double y)>& alpha_g);
  /// Sets alpha_g from a field indexed like the solver's (owned cells are read).
  void set_alpha_g(const std::vector<double>& alpha_g);
  /// Sets the gas state from a function of the cell centre; conservative variables use alpha_g.
  void set_state(const std::function<GasPrimitive(double x, double y)>& state);

  /// Largest stable step from the CFL condition (same on every rank).
  double stable_time_step() const;
  /// One full time step of length dt (all Runge-Kutta stages); alpha_g moves with its rate.
  void advance(double dt);

  // ---- what the coupling (and the outputs) read and write -----------------------------------
  const Grid& grid() const { return config_.grid; }
  const Slab& slab() const { return slab_; }
  const Slab& slab_of(int rank) const { return slabs_[rank]; }
  const GasSolverConfig& config() const { return config_; }
  MPI_Comm comm() const { return comm_; }
  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  double time() const { return time_; }
  long steps() const { return steps_; }
  long stages_per_step() const;

  /// Index of local cell (i, j) (i local, j global, both may be ghosts) in the field arrays.
  int index(int i, int j) const { return (j + kGhostLayers) * row_stride_ + (i + kGhostLayers); }
  /// index(i, j + 1) - index(i, j): the cells of a row, ghosts included (nx_local + 2 ghost
  /// layers).
  int row_stride() const { return row_stride_; }
  /// Primitive fields with ghost cells (after the last step), indexed by index(i, j).
  const std::vector<double>& rho() const { return rho_; }
  const std::vector<double>& u() const { return u_; }
  const std::vector<double>& v() const { return v_; }
  const std::vector<double>& p() const { return p_; }
  const std::vector<double>& T() const { return T_; }
  const std::vector<double>& alpha_g() const { return alpha_g_; }
  /// Writable: d(alpha_g)/dt per cell (indexed by index(i, j)), held over the next step.
  std::vector<double>& alpha_g_rate() { return alpha_g_rate_; }
  /// Writable sources per unit volume over the next step: f_gp (x, y) and s_gp + q_gp.
  std::vector<double>& momentum_source_x() { return source_mx_; }
  std::vector<double>& momentum_source_y() { return source_my_; }
  std::vector<double>& energy_source() { return source_e_; }

  /// Reverse halo exchange for cell-based deposits: adds what was deposited into ghost cells to
  /// the owning cells (the neighbour rank's, or across a periodic side) and, at physical
  /// boundaries, to the nearest interior cell; then zeroes the ghosts. The sum over owned cells
  /// of all ranks equals the sum deposited, exactly up to round-off.
  void fold_ghost_deposits(std::vector<double>& field) const;
  /// Fills the ghost cells of a cell field indexed like the solver's the way alpha_g's are: from
  /// the neighbour ranks, then its image at walls and periodic sides, the edge cell at inflow and
  /// outflow. Collective.
  void fill_ghosts(std::vector<double>& field);

  ConservedTotals conserved_totals() const;
  /// Time integral since the start of mass, momentum and energy that entered through each side
  /// (Side order; per unit depth; collective). With the sources, it closes the totals' budget.
  std::array<ConservedTotals, 4> boundary_inflow() const;
  /// Time integral since the start of the volume terms: momentum from f_gp and the
  /// non-conservative p grad alpha_g part of alpha_g grad p, energy from s_gp + q_gp - p
  /// d(alpha_g)/dt (per unit depth; collective). end - start = sum of boundary_inflow() +
  /// source_integral().
  ConservedTotals source_integral() const;
  const GasTimers& timers() const { return timers_; }
  const GasModel& gas() const { return config_.gas; }
  /// What the run should be told but need not stop for, in the order found (the same on every
  /// rank): thermally perfect air leaving its fitted range, once per run, with time and cell.
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  using ResidualKernel = void (GasSolver::*)();
  template <class Gas, class FluxFunction, class Reconstructor>
  void residual_kernel();
  ResidualKernel select_kernel() const;

  void update_primitives(double stage_time);
  // The message naming the first unphysical cell of local row j.
  std::string describe_unphysical_row(int j, double stage_time) const;
  // Thermally perfect air leaving its fitted range: one warning per run (collective).
  void warn_once_if_temperature_out_of_range();
  // The message naming the first cell of local row j outside thermally perfect air's range
  // (empty if none).
  std::string describe_temperature_out_of_range(int j, double stage_time) const;
  // Sends the owned columns next to each slab edge of `fields` to the neighbours' ghost columns.
  void exchange_halos(std::initializer_list<std::vector<double>*> fields);
  enum class Component { u, v };  // the velocity component normal to a boundary
  template <class Fill>
  void for_each_boundary_ghost(Fill&& fill) const;
  void fill_physical_boundaries();
  void residual();

  GasSolverConfig config_;
  MPI_Comm comm_;
  int rank_ = 0, ranks_ = 1, left_rank_ = MPI_PROC_NULL, right_rank_ = MPI_PROC_NULL;
  Slab slab_;
  std::vector<Slab> slabs_;
  int row_stride_ = 0;
  double time_ = 0.0, step_start_time_ = 0.0;
  bool state_set_ = false;  // set_state was called: alpha_g is fixed but through alpha_g_rate
  std::vector<std::string> warnings_;
  bool temperature_range_warned_ = false;
  long steps_ = 0;
  ResidualKernel kernel_;

  std::array<std::vector<double>, 4> conserved_, conserved_start_, residual_;
  std::vector<double> rho_, u_, v_, p_, T_, alpha_g_, alpha_g_start_, alpha_g_rate_;
  std::vector<double> source_mx_, source_my_, source_e_;
  std::vector<double> halo_send_, halo_recv_;
  FaceLine face_line_;
  std::vector<unsigned char> newton_pending_;  // per cell of a row: T(e) still to iterate
  std::array<std::array<double, 4>, 4> boundary_rate_{},
      boundary_inflow_{};  // [side][mass..energy]
  std::array<double, 4> source_rate_{}, source_integral_{};
  GasTimers timers_;
};

}  // namespace cfd
