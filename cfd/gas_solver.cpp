#include "cfd/gas_solver.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <type_traits>

#include "cfd/collective.hpp"
#include "cfd/flux/face_state.hpp"
#include "cfd/flux/hllc.hpp"
#include "cfd/flux/rusanov.hpp"
#include "cfd/flux/slau2.hpp"
#include "cfd/inline.hpp"
#include "cfd/reconstruction.hpp"

namespace cfd {

namespace {

constexpr int G = kGhostLayers;

// Row j of a y-periodic grid of ny rows, for j beyond [0, ny) by up to a few periods.
int wrap_row(int j, int ny) { return ((j % ny) + ny) % ny; }

// A flux function as a type, so that residual_kernel is compiled for each with the flux inlined.
template <Flux (*flux_function)(const FaceState&, const FaceState&, double, double)>
struct FluxOf {
  CFD_INLINE Flux operator()(const FaceState& l, const FaceState& r, double nx, double ny) const {
    return flux_function(l, r, nx, ny);
  }
};

/// Closes a face state with the gas model: T = p / (rho R), then c(T) and H = h(T) + |V|^2/2.
template <class Gas>
CFD_INLINE FaceState face_state(const Gas& gas, double rho, double u, double v, double p) {
  const double T = temperature(gas, rho, p);
  return FaceState{rho, u, v, p, gas.sound_speed(T), gas.enthalpy(T) + 0.5 * (u * u + v * v)};
}

double wall_seconds() { return MPI_Wtime(); }

/// The state the solver accepts: positive density and pressure, finite pressure and velocity.
CFD_INLINE bool physical_state(double rho, double u, double v, double p) {
  return rho > 0.0 && p > 0.0 && std::isfinite(p) && std::isfinite(u) && std::isfinite(v);
}

template <class Reconstructor>
Reconstructor make_reconstructor(const Numerics& numerics) {
  if constexpr (std::is_same_v<Reconstructor, MusclMinmod>)
    return MusclMinmod(numerics.kappa);
  else
    return Reconstructor{};
}

}  // namespace

const char* side_name(int side) {
  static const char* names[] = {"x_min", "x_max", "y_min", "y_max"};
  return names[side];
}

GasSolver::GasSolver(GasSolverConfig config, MPI_Comm comm)
    : config_(std::move(config)), comm_(comm) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &ranks_);
  const Grid& grid = config_.grid;
  if (grid.nx < 1 || grid.ny < 1) throw std::invalid_argument("grid needs nx >= 1 and ny >= 1");
  slabs_ = decompose(grid, ranks_, config_.x_cuts);
  slab_ = slabs_[rank_];
  const bool periodic_x = config_.boundary[kXMin].type == BoundaryType::periodic;
  if (periodic_x != (config_.boundary[kXMax].type == BoundaryType::periodic) ||
      (config_.boundary[kYMin].type == BoundaryType::periodic) !=
          (config_.boundary[kYMax].type == BoundaryType::periodic))
    throw std::invalid_argument("a periodic boundary must be set on both opposite sides");
  // Periodic x wraps through the halo exchange, with itself on a single rank.
  if (rank_ > 0 || periodic_x) left_rank_ = (rank_ - 1 + ranks_) % ranks_;
  if (rank_ < ranks_ - 1 || periodic_x) right_rank_ = (rank_ + 1) % ranks_;

  row_stride_ = slab_.nx_local + 2 * G;
  const int cells_with_ghosts = row_stride_ * (grid.ny + 2 * G);
  for (auto* field :
       {&rho_, &u_, &v_, &p_, &T_, &source_mx_, &source_my_, &source_e_, &alpha_g_rate_})
    field->assign(cells_with_ghosts, 0.0);
  alpha_g_.assign(cells_with_ghosts, 1.0);
  for (int k = 0; k < 4; ++k) {
    conserved_[k].assign(cells_with_ghosts, 0.0);
    residual_[k].assign(cells_with_ghosts, 0.0);
  }
  // Room for the most fields one exchange sends: rho, u, v, p and alpha_g.
  halo_send_.resize(5 * G * (grid.ny + 2 * G));
  face_line_.resize(slab_.nx_local + 1);
  newton_pending_.resize(slab_.nx_local);
  halo_recv_.resize(halo_send_.size());
  kernel_ = select_kernel();
}

long GasSolver::stages_per_step() const {
  return config_.numerics.time_integrator == TimeIntegrator::rk3 ? 3 : 1;
}

void GasSolver::set_alpha_g(const std::function<double(double, double)>& alpha_g) {
  if (state_set_)
    throw std::logic_error(
        "GasSolver::set_alpha_g after set_state: the conserved variables already hold alpha_g "
        "times the gas's; set alpha_g first, or change it in a run through alpha_g_rate()");
  const Grid& grid = config_.grid;
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < slab_.nx_local; ++i) {
      const double value = alpha_g(grid.x_centre(slab_.i_begin + i), grid.y_centre(j));
      if (!(value > 0.0 && value <= 1.0)) {
        std::ostringstream message;
        message << "alpha_g = " << value << " at (" << grid.x_centre(slab_.i_begin + i) << ", "
                << grid.y_centre(j) << ") is outside (0, 1]";
        throw std::invalid_argument(message.str());
      }
      alpha_g_[index(i, j)] = value;
    }
}

void GasSolver::set_alpha_g(const std::vector<double>& alpha_g) {
  const Grid& grid = config_.grid;
  set_alpha_g([&](double x, double y) {
    const int i = static_cast<int>(std::floor((x - grid.x_min) / grid.dx())) - slab_.i_begin;
    const int j = static_cast<int>(std::floor((y - grid.y_min) / grid.dy()));
    return alpha_g[index(i, j)];
  });
}

void GasSolver::set_state(const std::function<GasPrimitive(double, double)>& state) {
  const Grid& grid = config_.grid;
  std::visit(
      [&](const auto& gas) {
        for (int j = 0; j < grid.ny; ++j)
          for (int i = 0; i < slab_.nx_local; ++i) {
            const int c = index(i, j);
            const GasPrimitive s = state(grid.x_centre(slab_.i_begin + i), grid.y_centre(j));
            if (!physical_state(s.rho, s.u, s.v, s.p))
              throw std::invalid_argument(
                  "initial state needs rho > 0, finite p > 0 and finite velocity");
            const double T = temperature(gas, s.rho, s.p);
            const double a = alpha_g_[c];
            rho_[c] = s.rho, u_[c] = s.u, v_[c] = s.v, p_[c] = s.p, T_[c] = T;
            conserved_[0][c] = a * s.rho;
            conserved_[1][c] = a * s.rho * s.u;
            conserved_[2][c] = a * s.rho * s.v;
            conserved_[3][c] = a * s.rho * (gas.internal_energy(T) + 0.5 * (s.u * s.u + s.v * s.v));
          }
      },
      config_.gas);
  exchange_halos({&rho_, &u_, &v_, &p_, &alpha_g_});
  fill_physical_boundaries();
  state_set_ = true;
}

double GasSolver::stable_time_step() const {
  const Grid& grid = config_.grid;
  const double inv_dx = 1.0 / grid.dx(), inv_dy = grid.is_1d() ? 0.0 : 1.0 / grid.dy();
  double max_rate = 0.0;
  std::visit(
      [&](const auto& gas) {
        const auto rate = [&](double u, double v, double T) {
          const double sound = gas.sound_speed(T);
          return (std::abs(u) + sound) * inv_dx + (std::abs(v) + sound) * inv_dy;
        };
        for (int j = 0; j < grid.ny; ++j)
          for (int i = 0; i < slab_.nx_local; ++i) {
            const int c = index(i, j);
            max_rate = std::max(max_rate, rate(u_[c], v_[c], T_[c]));
          }
        // The waves entering through an inflow face carry the boundary state's speeds, which the
        // cells next to it may not have yet (a shock entering still gas).
        for (const BoundaryCondition& bc : config_.boundary) {
          if (bc.type != BoundaryType::inflow) continue;
          const GasPrimitive& s = bc.state;
          max_rate = std::max(max_rate, rate(s.u, s.v, temperature(gas, s.rho, s.p)));
        }
      },
      config_.gas);
  MPI_Allreduce(MPI_IN_PLACE, &max_rate, 1, MPI_DOUBLE, MPI_MAX, comm_);
  return config_.numerics.cfl / max_rate;
}

void GasSolver::advance(double dt) {
  step_start_time_ = time_;
  conserved_start_ = conserved_;
  alpha_g_start_ = alpha_g_;
  const int nxl = slab_.nx_local, ny = config_.grid.ny;

  // Shu-Osher TVD RK3: U <- a U_start + b (U + dt R(U)); Euler is its first stage alone.
  // flux_weight: the stage's share of the step's net flux, U_end = U_start + dt sum_s w_s R_s.
  struct Stage {
    double a, b, time_fraction, flux_weight;
  };
  static constexpr Stage kRk3[] = {{0.0, 1.0, 0.0, 1.0 / 6.0},
                                   {0.75, 0.25, 1.0, 1.0 / 6.0},
                                   {1.0 / 3.0, 2.0 / 3.0, 0.5, 2.0 / 3.0}};
  static constexpr Stage kEuler = {0.0, 1.0, 0.0, 1.0};
  const int stages = static_cast<int>(stages_per_step());
  for (int s = 0; s < stages; ++s) {
    const Stage& stage = stages == 1 ? kEuler : kRk3[s];
    const double stage_time = step_start_time_ + stage.time_fraction * dt;
    if (s > 0) update_primitives(stage_time);
    residual();
    for (int side = 0; side < 4; ++side)
      for (int k = 0; k < 4; ++k)
        boundary_inflow_[side][k] += dt * stage.flux_weight * boundary_rate_[side][k];
    for (int k = 0; k < 4; ++k) source_integral_[k] += dt * stage.flux_weight * source_rate_[k];
    const double t0 = wall_seconds();
    for (int k = 0; k < 4; ++k) {
      double* q = conserved_[k].data();
      const double* q0 = conserved_start_[k].data();
      const double* r = residual_[k].data();
      for (int j = 0; j < ny; ++j)
        for (int c = index(0, j), end = c + nxl; c < end; ++c)
          q[c] = stage.a * q0[c] + stage.b * (q[c] + dt * r[c]);
    }
    timers_.update += wall_seconds() - t0;
  }
  time_ = step_start_time_ + dt;
  ++steps_;
  update_primitives(time_);
  warn_once_if_temperature_out_of_range();
}

void GasSolver::warn_once_if_temperature_out_of_range() {
  // Once per step (not per stage: a warning, not a stop), until the first such cell is found.
  if (!std::holds_alternative<ThermallyPerfectAir>(config_.gas) || temperature_range_warned_)
    return;
  std::string out_of_range;
  for (int j = 0; j < config_.grid.ny && out_of_range.empty(); ++j)
    out_of_range = describe_temperature_out_of_range(j, time_);
  // The lowest rank's cell, on every rank; then no more checks this run.
  try {
    run_collectively(comm_, [&] {
      if (!out_of_range.empty()) throw std::runtime_error(out_of_range);
    });
  } catch (const std::runtime_error& warning) {
    warnings_.emplace_back(warning.what());
    temperature_range_warned_ = true;
  }
}

void GasSolver::update_primitives(double stage_time) {
  const double t0 = wall_seconds();
  const Grid& grid = config_.grid;
  const int nxl = slab_.nx_local;
  const double since_start = stage_time - step_start_time_;
  std::string failure;
  std::visit(
      [&](const auto& gas) {
        const double R = gas.gas_constant();
        // Raw pointers: stores through a std::vector member would make GCC reload its data
        // pointer every iteration and keep the loop scalar.
        const double *q0 = conserved_[0].data(), *q1 = conserved_[1].data(),
                     *q2 = conserved_[2].data(), *q3 = conserved_[3].data();
        const double *alpha_start = alpha_g_start_.data(), *alpha_rate = alpha_g_rate_.data();
        double *alpha_g = alpha_g_.data(), *rho = rho_.data(), *u = u_.data(), *v = v_.data(),
               *p = p_.data(), *T = T_.data();
        unsigned char* pending = newton_pending_.data();
        const auto internal_energy = [=](int c) {
          return q3[c] / q0[c] - 0.5 * (u[c] * u[c] + v[c] * v[c]);
        };
        for (int j = 0; j < grid.ny; ++j) {
          const int row = index(0, j);
          // Vectorised pass: T by a fixed number of Newton steps from the cell's previous T.
          int unconverged = 0;
#pragma omp simd reduction(+ : unconverged)
          for (int c = row; c < row + nxl; ++c) {
            // alpha_g moves linearly over the step at its prescribed rate.
            alpha_g[c] = alpha_start[c] + since_start * alpha_rate[c];
            rho[c] = q0[c] / alpha_g[c];
            u[c] = q1[c] / q0[c];
            v[c] = q2[c] / q0[c];
            bool converged = true;
            T[c] = gas.temperature_from_internal_energy_fixed_steps(internal_energy(c), T[c],
                                                                    converged);
            p[c] = rho[c] * R * T[c];
            pending[c - row] = !converged;
            unconverged += !converged;
          }
          // Cells right at a strong shock (or with bad states) iterate to convergence.
          if (unconverged > 0)
            for (int c = row; c < row + nxl; ++c) {
              if (!pending[c - row]) continue;
              T[c] = gas.temperature_from_internal_energy(internal_energy(c), T[c]);
              p[c] = rho[c] * R * T[c];
            }
          int unphysical = 0;
#pragma omp simd reduction(+ : unphysical)
          for (int c = row; c < row + nxl; ++c)
            unphysical += !physical_state(rho[c], u[c], v[c], p[c]);
          if (unphysical > 0 && failure.empty()) failure = describe_unphysical_row(j, stage_time);
        }
      },
      config_.gas);
  timers_.primitives += wall_seconds() - t0;
  // Every rank stops at the same point with the same message, and none hangs.
  run_collectively<UnphysicalState>(comm_, [&] {
    if (!failure.empty()) throw std::runtime_error(failure);
  });

  exchange_halos({&rho_, &u_, &v_, &p_, &alpha_g_});
  fill_physical_boundaries();
}

std::string GasSolver::describe_temperature_out_of_range(int j, double stage_time) const {
  constexpr double T_min = ThermallyPerfectAir::kMinFittedTemperature;
  constexpr double T_max = ThermallyPerfectAir::kMaxFittedTemperature;
  const int row = index(0, j);
  int outside = 0;
#pragma omp simd reduction(+ : outside)
  for (int c = row; c < row + slab_.nx_local; ++c) outside += !(T_[c] >= T_min && T_[c] <= T_max);
  if (outside == 0) return {};
  for (int i = 0; i < slab_.nx_local; ++i) {
    const double T = T_[index(i, j)];
    if (T >= T_min && T <= T_max) continue;
    std::ostringstream message;
    message << "at t = " << stage_time << " s the gas in cell (i = " << slab_.i_begin + i
            << ", j = " << j << ") at x = " << config_.grid.x_centre(slab_.i_begin + i)
            << " m, y = " << config_.grid.y_centre(j) << " m has T = " << T
            << " K, outside thermally perfect air's range " << T_min << "-" << T_max
            << " K: its NASA-7 polynomials are extrapolated there (first such cell; not "
               "reported again)";
    return message.str();
  }
  return {};
}

std::string GasSolver::describe_unphysical_row(int j, double stage_time) const {
  const Grid& grid = config_.grid;
  for (int i = 0; i < slab_.nx_local; ++i) {
    const int c = index(i, j);
    if (physical_state(rho_[c], u_[c], v_[c], p_[c])) continue;
    std::ostringstream message;
    message << "unphysical gas state at t = " << stage_time
            << " s in cell (i = " << slab_.i_begin + i << ", j = " << j
            << ") at x = " << grid.x_centre(slab_.i_begin + i) << " m, y = " << grid.y_centre(j)
            << " m: rho = " << rho_[c] << " kg/m^3, u = " << u_[c] << " m/s, v = " << v_[c]
            << " m/s, p = " << p_[c] << " Pa, T = " << T_[c] << " K, alpha_g = " << alpha_g_[c];
    if (std::isnan(T_[c]) && rho_[c] > 0.0 && std::isfinite(rho_[c]))
      message << " (the gas model has no temperature for this cell's internal energy)";
    return message.str();
  }
  return "unphysical gas state in row " + std::to_string(j);
}

void GasSolver::exchange_halos(std::initializer_list<std::vector<double>*> fields) {
  if (left_rank_ == MPI_PROC_NULL && right_rank_ == MPI_PROC_NULL) return;
  const double t0 = wall_seconds();
  const int rows = config_.grid.ny + 2 * G, nxl = slab_.nx_local;
  const int count = static_cast<int>(fields.size()) * rows * G;
  // Two shifts: owned columns next to each edge go to the neighbour's ghost columns.
  for (int direction = 0; direction < 2; ++direction) {
    const bool to_right = direction == 0;
    const int send_first = to_right ? nxl - G : 0;  // owned columns sent
    const int recv_first = to_right ? -G : nxl;     // ghost columns received
    const int dest = to_right ? right_rank_ : left_rank_;
    const int source = to_right ? left_rank_ : right_rank_;
    int n = 0;
    for (auto* field : fields)
      for (int j = -G; j < rows - G; ++j)
        for (int k = 0; k < G; ++k) halo_send_[n++] = (*field)[index(send_first + k, j)];
    MPI_Sendrecv(halo_send_.data(), count, MPI_DOUBLE, dest, direction, halo_recv_.data(), count,
                 MPI_DOUBLE, source, direction, comm_, MPI_STATUS_IGNORE);
    if (source == MPI_PROC_NULL) continue;
    n = 0;
    for (auto* field : fields)
      for (int j = -G; j < rows - G; ++j)
        for (int k = 0; k < G; ++k) (*field)[index(recv_first + k, j)] = halo_recv_[n++];
  }
  timers_.halo += wall_seconds() - t0;
}

template <class Fill>
void GasSolver::for_each_boundary_ghost(Fill&& fill) const {
  // fill(bc, g, mirror, edge, normal_velocity) for ghost cell g: `mirror` is its image across the
  // boundary (or, for periodic sides, the wrapped cell), `edge` the interior cell next to it.
  const int nxl = slab_.nx_local, ny = config_.grid.ny;
  const auto& bc = config_.boundary;
  // x sides: only on the outer slabs; periodic x is done by the halo exchange (also on one rank).
  if (left_rank_ == MPI_PROC_NULL)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < G; ++k)
        fill(bc[kXMin], index(-1 - k, j), index(k, j), index(0, j), Component::u);
  if (right_rank_ == MPI_PROC_NULL)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < G; ++k)
        fill(bc[kXMax], index(nxl + k, j), index(nxl - 1 - k, j), index(nxl - 1, j), Component::u);
  // y sides on every slab, across the x ghost columns too so that corners are defined.
  const bool periodic_y = bc[kYMin].type == BoundaryType::periodic;
  for (int i = -G; i < nxl + G; ++i)
    for (int k = 0; k < G; ++k) {
      const int inside = std::min(k, ny - 1);  // a 1-D run has a single row to mirror
      fill(bc[kYMin], index(i, -1 - k), index(i, periodic_y ? wrap_row(-1 - k, ny) : inside),
           index(i, 0), Component::v);
      fill(bc[kYMax], index(i, ny + k),
           index(i, periodic_y ? wrap_row(ny + k, ny) : ny - 1 - inside), index(i, ny - 1),
           Component::v);
    }
}

namespace {
// The ghost value of a cell field that follows the interior (alpha_g): its image at walls and
// periodic sides, the edge cell at inflow and outflow.
double follow_interior(const BoundaryCondition& bc, const std::vector<double>& field, int mirror,
                       int edge) {
  const bool mirrored = bc.type == BoundaryType::wall || bc.type == BoundaryType::periodic;
  return field[mirrored ? mirror : edge];
}
}  // namespace

void GasSolver::fill_physical_boundaries() {
  std::array<std::vector<double>*, 4> fields = {&rho_, &u_, &v_, &p_};
  for_each_boundary_ghost(
      [&](const BoundaryCondition& bc, int g, int mirror, int edge, Component normal) {
        std::vector<double>& normal_velocity = normal == Component::u ? u_ : v_;
        switch (bc.type) {
          case BoundaryType::wall:
            for (auto* f : fields) (*f)[g] = (*f)[mirror];
            normal_velocity[g] = -normal_velocity[mirror];
            break;
          case BoundaryType::outflow:
            for (auto* f : fields) (*f)[g] = (*f)[edge];
            break;
          case BoundaryType::inflow:
            rho_[g] = bc.state.rho, u_[g] = bc.state.u, v_[g] = bc.state.v, p_[g] = bc.state.p;
            break;
          case BoundaryType::periodic:
            for (auto* f : fields) (*f)[g] = (*f)[mirror];
            break;
        }
        alpha_g_[g] = follow_interior(bc, alpha_g_, mirror, edge);
      });
}

void GasSolver::fill_ghosts(std::vector<double>& field) {
  exchange_halos({&field});
  for_each_boundary_ghost(
      [&](const BoundaryCondition& bc, int g, int mirror, int edge, Component /*normal*/) {
        field[g] = follow_interior(bc, field, mirror, edge);
      });
}

void GasSolver::residual() {
  const double t0 = wall_seconds();
  (this->*kernel_)();
  // Non-conservative and external sources: -p d(alpha_g)/dt + s_gp + q_gp, and f_gp.
  const int nxl = slab_.nx_local, ny = config_.grid.ny;
  double sums[3] = {0.0, 0.0, 0.0};
  for (int j = 0; j < ny; ++j)
    for (int c = index(0, j), end = c + nxl; c < end; ++c) {
      const double energy = source_e_[c] - p_[c] * alpha_g_rate_[c];
      residual_[1][c] += source_mx_[c];
      residual_[2][c] += source_my_[c];
      residual_[3][c] += energy;
      sums[0] += source_mx_[c], sums[1] += source_my_[c], sums[2] += energy;
    }
  const double volume = config_.grid.cell_volume();
  source_rate_[1] += sums[0] * volume;  // the kernel set the pressure (alpha grad p) part
  source_rate_[2] += sums[1] * volume;
  source_rate_[3] = sums[2] * volume;
  timers_.fluxes += wall_seconds() - t0;
}

// The finite-volume residual R = -(1/V) sum_faces alpha_f (F - p_cell n) |face|, with the flux F
// from the reconstructed face states. Subtracting the cell's own pressure is the discrete
// alpha_g grad p: with uniform p and no flow every F equals p n exactly, so R = 0 exactly over any
// alpha_g. For uniform alpha_g the p_cell terms cancel and the scheme is conservative.
// Each line of faces is done in three tight loops (reconstruct, flux, accumulate) over
// contiguous buffers, which the compiler vectorises; there are no per-face calls.
template <class Gas, class FluxFunction, class Reconstructor>
void GasSolver::residual_kernel() {
  const Gas& gas = std::get<Gas>(config_.gas);
  const FluxFunction flux_function{};
  const Reconstructor reconstructor = make_reconstructor<Reconstructor>(config_.numerics);
  const int nxl = slab_.nx_local, ny = config_.grid.ny;
  // No clearing: the x sweep assigns R of every owned cell, the y sweep adds to it, and the
  // ghost entries are never read.
  double* r_mass = residual_[0].data();
  double* r_mx = residual_[1].data();
  double* r_my = residual_[2].data();
  double* r_e = residual_[3].data();
  const double* p = p_.data();
  const double* alpha = alpha_g_.data();
  FaceLine& line = face_line_;
  const double cell_volume = config_.grid.cell_volume();
  // This slab's faces on the domain's x sides (no neighbour rank there), and whether the y sides
  // are physical boundaries (not periodic).
  const bool owns_x_min_face = left_rank_ == MPI_PROC_NULL,
             owns_x_max_face = right_rank_ == MPI_PROC_NULL;
  const bool y_sides_physical = config_.boundary[kYMin].type != BoundaryType::periodic;
  for (auto& side : boundary_rate_) side.fill(0.0);
  double pressure_term_x = 0.0,
         pressure_term_y = 0.0;  // sum over cells of p_c sum_f alpha_f n_f / h
  // Inflow through a physical side: +flux at x_min/y_min, -flux at x_max/y_max.
  auto add_boundary = [&](int side, int f, double sign) {
    for (int k = 0; k < 4; ++k) boundary_rate_[side][k] += sign * line.flux[k][f] * cell_volume;
  };

  // Fluxes through the n faces of a line; face f lies between cells first + f and
  // first + f + stride. Results land in line.flux[k] scaled by alpha_f / h.
  auto line_fluxes = [&](int first, int stride, int n, double nx, double ny_, double inv_h) {
    const std::array<const double*, 4> primitive = {rho_.data(), u_.data(), v_.data(), p_.data()};
    for (int q = 0; q < 4; ++q)
      reconstruct_line(reconstructor, primitive[q] + first, stride, n, line.left[q].data(),
                       line.right[q].data());
      // One vectorised loop per line (docs/fluxes.md): every per-face decision is a select.
#pragma omp simd
    for (int f = 0; f < n; ++f) {
      const FaceState left =
          face_state(gas, line.left[0][f], line.left[1][f], line.left[2][f], line.left[3][f]);
      const FaceState right =
          face_state(gas, line.right[0][f], line.right[1][f], line.right[2][f], line.right[3][f]);
      const Flux flux = flux_function(left, right, nx, ny_);
      const int cl = first + f;
      const double weight = 0.5 * (alpha[cl] + alpha[cl + stride]) * inv_h;
      line.flux[0][f] = weight * flux.mass;
      line.flux[1][f] = weight * flux.mom_x;
      line.flux[2][f] = weight * flux.mom_y;
      line.flux[3][f] = weight * flux.energy;
      line.weight[f] = weight;
    }
  };

  // x-faces of row j: face f between local cells f - 1 and f, f = 0..nxl.
  const double inv_dx = 1.0 / config_.grid.dx();
  for (int j = 0; j < ny; ++j) {
    const int first = index(-1, j);
    line_fluxes(first, 1, nxl + 1, 1.0, 0.0, inv_dx);
    if (owns_x_min_face) add_boundary(kXMin, 0, 1.0);
    if (owns_x_max_face) add_boundary(kXMax, nxl, -1.0);
    for (int i = 0; i < nxl; ++i) {
      const int c = first + 1 + i;  // cell i: face i on its left, face i + 1 on its right
      r_mass[c] = line.flux[0][i] - line.flux[0][i + 1];
      r_mx[c] = (line.flux[1][i] - line.weight[i] * p[c]) -
                (line.flux[1][i + 1] - line.weight[i + 1] * p[c]);
      pressure_term_x += p[c] * (line.weight[i + 1] - line.weight[i]);
      r_my[c] = line.flux[2][i] - line.flux[2][i + 1];
      r_e[c] = line.flux[3][i] - line.flux[3][i + 1];
    }
  }
  source_rate_[1] = pressure_term_x * cell_volume;
  source_rate_[2] = 0.0;
  if (config_.grid.is_1d()) return;
  // y-faces: face row j between rows j - 1 and j, j = 0..ny; each face row feeds two cell rows.
  const double inv_dy = 1.0 / config_.grid.dy();
  for (int j = 0; j <= ny; ++j) {
    const int first = index(0, j - 1);
    line_fluxes(first, row_stride_, nxl, 0.0, 1.0, inv_dy);
    if (y_sides_physical && (j == 0 || j == ny))
      for (int i = 0; i < nxl; ++i) add_boundary(j == 0 ? kYMin : kYMax, i, j == 0 ? 1.0 : -1.0);
    if (j > 0)  // outflow of the row below
      for (int i = 0; i < nxl; ++i) {
        const int c = first + i;
        r_mass[c] -= line.flux[0][i];
        r_mx[c] -= line.flux[1][i];
        r_my[c] -= line.flux[2][i] - line.weight[i] * p[c];
        r_e[c] -= line.flux[3][i];
        pressure_term_y += line.weight[i] * p[c];
      }
    if (j < ny)  // inflow of the row above
      for (int i = 0; i < nxl; ++i) {
        const int c = first + row_stride_ + i;
        r_mass[c] += line.flux[0][i];
        r_mx[c] += line.flux[1][i];
        r_my[c] += line.flux[2][i] - line.weight[i] * p[c];
        r_e[c] += line.flux[3][i];
        pressure_term_y -= line.weight[i] * p[c];
      }
  }
  source_rate_[2] = pressure_term_y * cell_volume;
}

GasSolver::ResidualKernel GasSolver::select_kernel() const {
  // All (gas, flux, reconstruction) combinations are compiled; the case file picks one by name.
  auto with_reconstruction = [this](auto gas_tag, auto flux_tag) -> ResidualKernel {
    using Gas = decltype(gas_tag);
    using FluxFunction = decltype(flux_tag);
    switch (config_.numerics.reconstruction) {
      case Reconstruction::first_order:
        return &GasSolver::residual_kernel<Gas, FluxFunction, FirstOrder>;
      case Reconstruction::muscl_minmod:
        return &GasSolver::residual_kernel<Gas, FluxFunction, MusclMinmod>;
      case Reconstruction::muscl_van_leer:
        return &GasSolver::residual_kernel<Gas, FluxFunction, MusclVanLeer>;
    }
    return nullptr;
  };
  auto with_flux = [&](auto gas_tag) -> ResidualKernel {
    switch (config_.numerics.flux) {
      case FluxScheme::slau2:
        return with_reconstruction(gas_tag, FluxOf<slau2_flux>{});
      case FluxScheme::hllc:
        return with_reconstruction(gas_tag, FluxOf<hllc_flux>{});
      case FluxScheme::rusanov:
        return with_reconstruction(gas_tag, FluxOf<rusanov_flux>{});
    }
    return nullptr;
  };
  return std::visit([&](const auto& gas) { return with_flux(std::decay_t<decltype(gas)>{}); },
                    config_.gas);
}

void GasSolver::fold_ghost_deposits(std::vector<double>& field) const {
  const int nxl = slab_.nx_local, ny = config_.grid.ny, rows = ny + 2 * G;
  const bool periodic_y = config_.boundary[kYMin].type == BoundaryType::periodic;
  // y ghosts first (local to every rank), over all columns including the x ghosts.
  for (int i = -G; i < nxl + G; ++i)
    for (int k = 0; k < G; ++k) {
      double& below = field[index(i, -1 - k)];
      double& above = field[index(i, ny + k)];
      field[index(i, periodic_y ? wrap_row(ny - 1 - k, ny) : 0)] += below;
      field[index(i, periodic_y ? wrap_row(k, ny) : ny - 1)] += above;
      below = above = 0.0;
    }
  // x ghosts: to the neighbour's edge columns, or folded onto our own edge at a physical side.
  std::vector<double> send(static_cast<size_t>(G) * rows), receive(send.size());
  for (int direction = 0; direction < 2; ++direction) {
    const bool to_right = direction == 0;
    const int ghost_first = to_right ? nxl : -G;
    const int dest = to_right ? right_rank_ : left_rank_;
    const int source = to_right ? left_rank_ : right_rank_;
    if (dest == MPI_PROC_NULL) {
      const int edge = to_right ? nxl - 1 : 0;
      for (int j = 0; j < ny; ++j)
        for (int k = 0; k < G; ++k) {
          field[index(edge, j)] += field[index(ghost_first + k, j)];
          field[index(ghost_first + k, j)] = 0.0;
        }
    }
    int n = 0;
    for (int j = -G; j < rows - G; ++j)
      for (int k = 0; k < G; ++k)
        send[n++] = dest == MPI_PROC_NULL ? 0.0 : field[index(ghost_first + k, j)];
    MPI_Sendrecv(send.data(), n, MPI_DOUBLE, dest, 10 + direction, receive.data(), n, MPI_DOUBLE,
                 source, 10 + direction, comm_, MPI_STATUS_IGNORE);
    if (dest != MPI_PROC_NULL)
      for (int j = -G; j < rows - G; ++j)
        for (int k = 0; k < G; ++k) field[index(ghost_first + k, j)] = 0.0;
    if (source == MPI_PROC_NULL) continue;
    // What the left neighbour put in its right ghosts lands on our first columns, and vice versa.
    const int owned_first = to_right ? 0 : nxl - G;
    n = 0;
    for (int j = -G; j < rows - G; ++j)
      for (int k = 0; k < G; ++k) field[index(owned_first + k, j)] += receive[n++];
  }
}

ConservedTotals GasSolver::source_integral() const {
  std::array<double, 4> sums = source_integral_;
  MPI_Allreduce(MPI_IN_PLACE, sums.data(), 4, MPI_DOUBLE, MPI_SUM, comm_);
  return ConservedTotals{sums[0], sums[1], sums[2], sums[3]};
}

std::array<ConservedTotals, 4> GasSolver::boundary_inflow() const {
  std::array<std::array<double, 4>, 4> sums = boundary_inflow_;
  MPI_Allreduce(MPI_IN_PLACE, sums.data(), 16, MPI_DOUBLE, MPI_SUM, comm_);
  std::array<ConservedTotals, 4> totals;
  for (int side = 0; side < 4; ++side)
    totals[side] = ConservedTotals{sums[side][0], sums[side][1], sums[side][2], sums[side][3]};
  return totals;
}

ConservedTotals GasSolver::conserved_totals() const {
  double sums[4] = {0.0, 0.0, 0.0, 0.0};
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < config_.grid.ny; ++j)
      for (int c = index(0, j), end = c + slab_.nx_local; c < end; ++c) sums[k] += conserved_[k][c];
  MPI_Allreduce(MPI_IN_PLACE, sums, 4, MPI_DOUBLE, MPI_SUM, comm_);
  const double volume = config_.grid.cell_volume();
  return ConservedTotals{sums[0] * volume, sums[1] * volume, sums[2] * volume, sums[3] * volume};
}

}  // namespace cfd
