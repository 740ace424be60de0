#include "driver/run.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <new>
#include <optional>
#include <set>
#include <stdexcept>
#include <utility>

#include "cfd/collective.hpp"
#include "cfd/format.hpp"
#include "cfd/gas_solver.hpp"
#include "cfd/output.hpp"
#include "driver/summary.hpp"

namespace driver {

namespace {

// When and on how loaded a machine a run started: its timings mean little without them.
std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}
double load_average_1min() {  // -1 where /proc/loadavg is not there
  std::ifstream file("/proc/loadavg");
  double load = -1.0;
  return (file >> load) ? load : -1.0;
}

// An earlier run's outputs in the same directory must not stand beside this run's as if they
// were its own (a summary that says "completed", snapshots beyond this run's last, a centerline
// of a run that stopped before writing its own). Only the files cfddem and the coupled
// LIGGGHTS write (docs/outputs.md) are removed.
void remove_earlier_outputs(const std::string& dir) {
  static const std::set<std::string> kNames = {
      "summary.json",    "probes.csv",    "final_centerline.csv", "fields.xdmf",    "snapshots.csv",
      "row_history.csv", "particles.csv", "liggghts.log",         "liggghts.screen"};
  // fields_NNNN.h5, parcels_NNNN.csv and parcels_*.dump
  const auto numbered = [](const std::string& name, const std::string& stem,
                           const std::string& extension) {
    if (name.size() <= stem.size() + extension.size() || name.rfind(stem, 0) != 0 ||
        name.compare(name.size() - extension.size(), extension.size(), extension) != 0)
      return false;
    const std::string middle =
        name.substr(stem.size(), name.size() - stem.size() - extension.size());
    return std::all_of(middle.begin(), middle.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    if (!entry.is_regular_file(error)) continue;
    const std::string name = entry.path().filename().string();
    if (kNames.count(name) || numbered(name, "fields_", ".h5") ||
        numbered(name, "parcels_", ".csv") || numbered(name, "parcels_", ".dump"))
      std::filesystem::remove(entry.path(), error);
  }
}

// Creates `dir` and checks that files can be written in it, before LIGGGHTS opens its log there
// (LIGGGHTS aborts the MPI job without a message when it cannot).
void prepare_output_directory(const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw std::runtime_error("output directory " + dir + ": " + error.message());
  remove_earlier_outputs(dir);
  const std::filesystem::path probe = std::filesystem::path(dir) / ".cfddem_write_test";
  std::FILE* file = std::fopen(probe.c_str(), "w");
  if (file == nullptr) throw std::runtime_error("output directory " + dir + ": cannot write in it");
  std::fclose(file);
  std::filesystem::remove(probe, error);
}

// A grid too large for the memory is named by its size on every rank, instead of a bare
// std::bad_alloc (or a rank left waiting for one that failed).
cfd::GasSolver allocate_solver(const cfd::GasSolverConfig& config, MPI_Comm comm) {
  std::optional<cfd::GasSolver> solver;
  cfd::run_collectively(comm, [&] {
    try {
      solver.emplace(config, comm);
    } catch (const std::bad_alloc&) {
      const cfd::Grid& grid = config.grid;
      throw std::runtime_error("grid.nx x grid.ny = " + std::to_string(grid.nx) + " x " +
                               std::to_string(grid.ny) + " = " +
                               std::to_string(static_cast<long>(grid.nx) * grid.ny) +
                               " cells: the gas fields do not fit in memory");
    }
  });
  return std::move(*solver);
}

// A wall time for the progress line, in the largest unit below 120 of the next smaller one.
std::string format_seconds(double seconds) {
  char text[32];
  if (seconds < 120.0)
    std::snprintf(text, sizeof text, "%.1f s", seconds);
  else if (seconds < 120.0 * 60.0)
    std::snprintf(text, sizeof text, "%.1f min", seconds / 60.0);
  else if (seconds < 48.0 * 3600.0)
    std::snprintf(text, sizeof text, "%.1f h", seconds / 3600.0);
  else
    std::snprintf(text, sizeof text, "%.3g days", seconds / 86400.0);
  return text;
}

}  // namespace

class Run::Impl {
 public:
  Impl(const cfd::GasCase& gas_case, RunSettings settings, const coupling::DemSettings* dem,
       MPI_Comm comm)
      : settings_(std::move(settings)),
        solver_(allocate_solver(gas_case.solver, comm)),
        warnings_(gas_case.warnings) {
    warnings_.insert(warnings_.end(), settings_.warnings.begin(), settings_.warnings.end());
    cfd::run_collectively(comm, [&] {
      if (solver_.rank() == 0) prepare_output_directory(settings_.output_dir);
    });
    const double t0 = MPI_Wtime();
    if (dem != nullptr) {
      // Sets the gas's alpha_g from the parcels (with dem.alpha_g_feedback).
      dem_ = std::make_unique<coupling::DemCoupling>(
          *dem, solver_, settings_.output_dir,
          [this](const std::string& error) { write_stopped_summary("error: LIGGGHTS: " + error); });
      particle_interval_ = dem->particle_interval;
      cfd::run_collectively(comm, [&] {
        if (solver_.rank() != 0) return;
        particles_ = std::fopen(path("particles.csv").c_str(), "w");
        if (particles_ == nullptr)
          throw std::runtime_error(path("particles.csv") + ": cannot open for writing");
        std::fprintf(particles_,
                     "t,n,upf,dpf,u_mean,T_mean,drag_x_mean,pgrad_x_mean,contact_x_mean,heat_mean,"
                     "re_mean\n");
        cfd::flush_or_throw(particles_, path("particles.csv"));
      });
    } else {
      // Collective: a cell the check refuses lies on one rank only.
      cfd::run_collectively(comm, [&] {
        solver_.set_alpha_g([&](double x, double y) { return gas_case.alpha_g_at(x, y); });
      });
    }
    cfd::run_collectively(comm, [&] { solver_.set_state(gas_case.initial_state); });
    if (dem_) dem_->start();
    probes_ = std::make_unique<cfd::ProbeRecorder>(solver_, settings_.probes, path("probes.csv"));
    fields_ = std::make_unique<cfd::FieldWriter>(settings_.output_dir);
    if (settings_.row_history_interval >= 0.0)
      row_history_ = std::make_unique<cfd::RowHistory>(solver_, settings_.row_history_y,
                                                       path("row_history.csv"));
    totals_start_ = solver_.conserved_totals();
    if (dem_) particles_start_ = dem_->statistics();
    setup_seconds_ = MPI_Wtime() - t0;
  }

  ~Impl() {
    if (particles_ != nullptr) std::fclose(particles_);
  }

  /// Runs to t_end; returns the failure message if the gas went unphysical (empty if not).
  std::string run() {
    const double wall_start = MPI_Wtime();
    double last_progress = wall_start;
    next_ = {settings_.probe_interval, settings_.field_interval, particle_interval_,
             settings_.row_history_interval, 0};
    std::string failure;
    try {
      require_a_coupled_step();
      write_outputs(true);
      if (dem_) dem_->stop_if_drag_unstable(0);  // found at the set-up
      while (!finished()) {
        const double dt_cfl = solver_.stable_time_step();
        stop_if_endless(dt_cfl);
        double dt = clipped_to_output_times(std::min(dt_cfl, settings_.t_end - solver_.time()));
        if (dem_) dt = advance_parcels(dt_cfl, dt);
        require_the_clock_to_move(dt, dt_cfl);
        const double t0 = MPI_Wtime();
        solver_.advance(dt);
        print_new_solver_warnings();
        gas_seconds_ += MPI_Wtime() - t0;
        last_dt_ = dt;
        last_cfl_dt_ = dt_cfl;
        const double t1 = MPI_Wtime();
        record_due_outputs();
        output_seconds_ += MPI_Wtime() - t1;
        if (MPI_Wtime() - last_progress >= settings_.progress_interval) {
          print_progress(MPI_Wtime() - wall_start);
          last_progress = MPI_Wtime();
        }
      }
      wall_seconds_ = MPI_Wtime() - wall_start;
      warn_if_ended_by_max_steps();
      write_outputs(false);
      print_progress(wall_seconds_);
    } catch (const cfd::UnphysicalState& error) {
      failure = error.what();
      wall_seconds_ = MPI_Wtime() - wall_start;
    } catch (const std::exception& error) {
      // Any other error on the way (a LIGGGHTS timestep the gas step no longer allows, a file
      // that cannot be written): the summary records it and how far the run got, then main
      // reports it. The outputs written so far stay as they are.
      wall_seconds_ = MPI_Wtime() - wall_start;
      try {
        write_summary("error: " + std::string(error.what()));
      } catch (const std::exception&) {  // the original error is the one to report
      }
      throw;
    }
    write_summary(failure.empty() ? std::string("completed") : "unphysical: " + failure);
    return failure;
  }

 private:
  // An output is due once the clock has reached its time (to round-off).
  bool due(double time) const { return solver_.time() >= time * (1.0 - 1e-12); }

  // The gas step, shortened to end at the next field snapshot time and at t_impact.
  double clipped_to_output_times(double dt) const {
    if (settings_.field_interval > 0.0) dt = std::min(dt, next_.field - solver_.time());
    if (next_.field_time < settings_.field_times.size())
      dt = std::min(dt, settings_.field_times[next_.field_time] - solver_.time());
    if (settings_.t_impact > solver_.time()) dt = std::min(dt, settings_.t_impact - solver_.time());
    return dt;
  }

  // Output times may clip a gas-only step to zero once (an output due now, written after it; a
  // coupled step is at least one DEM step), but a step back or a second standstill in a row (also
  // a CFL step too small to move the clock) would loop for ever.
  void require_the_clock_to_move(double dt, double dt_cfl) {
    const bool moves_clock = solver_.time() + dt > solver_.time();
    if (!moves_clock && (dt < 0.0 || !last_step_moved_clock_)) {
      throw std::runtime_error(cfd::format_text(
          "at t = %.6e s the time step %.3e s (CFL step %.3e s, shortened to the next "
          "output time) no longer advances the time",
          solver_.time(), dt, dt_cfl));
    }
    last_step_moved_clock_ = moves_clock;
  }

  // After a gas step: the impact's budgets, then whichever of the row history, probes, particle
  // statistics and field snapshot are due.
  void record_due_outputs() {
    if (!impact_recorded_ && settings_.t_impact >= 0.0 && due(settings_.t_impact)) {
      inflow_at_impact_ = solver_.boundary_inflow()[cfd::kXMin];
      if (dem_) exchange_at_impact_ = dem_->exchange_totals();
      impact_recorded_ = true;
    }
    if (row_history_ && due(next_.row)) {
      row_history_->record(solver_);
      next_.row += settings_.row_history_interval;
    }
    if (due(next_.probe)) {
      probes_->record(solver_);
      next_.probe += settings_.probe_interval;
    }
    if (dem_ && due(next_.particles)) {
      record_particles();
      next_.particles += particle_interval_;
    }
    bool snapshot = false;
    if (settings_.field_interval > 0.0 && due(next_.field)) {
      snapshot = true;
      next_.field += settings_.field_interval;
    }
    // A coupled step may overshoot a requested time by less than one DEM step.
    const double late = dem_ ? 0.5 * dem_->dem_time_step() : 1e-12 * settings_.t_end;
    while (next_.field_time < settings_.field_times.size() &&
           solver_.time() >= settings_.field_times[next_.field_time] - late) {
      snapshot = true;
      ++next_.field_time;
    }
    if (snapshot) write_snapshot();
  }

  std::string path(const std::string& name) const { return settings_.output_dir + "/" + name; }

  // A CFL step so small that reaching t_end would take more than kMaxSteps gas steps (a domain of
  // 1e-300 m, gamma = 1e300: each step still moves the clock) is a run that would not end in any
  // useful time, not one to make. time.max_steps bounds a run on purpose.
  void stop_if_endless(double dt_cfl) const {
    constexpr double kMaxSteps = 1e9;
    if (settings_.max_steps > 0) return;
    const double steps = (settings_.t_end - solver_.time()) / dt_cfl;
    if (!(steps > kMaxSteps)) return;
    throw std::runtime_error(cfd::format_text(
        "at t = %.6e s the CFL time step is %.3e s: reaching time.t_end = %.6e s would "
        "take %.3e more gas steps (more than %.0e); check the cell size (grid.x_min, "
        "grid.x_max, grid.nx, ...) and the signal speeds |u| + c of the states and of "
        "gas.gamma (time.max_steps bounds a run on purpose)",
        solver_.time(), dt_cfl, settings_.t_end, steps, kMaxSteps));
  }

  bool finished() const { return reached_max_steps() || reached_t_end(); }
  bool reached_max_steps() const {
    return settings_.max_steps > 0 && solver_.steps() >= settings_.max_steps;
  }
  bool reached_t_end() const {
    // A coupled run moves in whole DEM steps: it is done when less than half of one is left.
    const double tolerance = dem_ ? 0.5 * dem_->dem_time_step() : 1e-14 * settings_.t_end;
    return settings_.t_end - solver_.time() <= tolerance;
  }

  // A run that time.max_steps ended before time.t_end is complete as asked, but its outputs end
  // early: a warning says so (printed, and in summary.json's warnings).
  void warn_if_ended_by_max_steps() {
    if (reached_t_end()) return;
    warnings_.push_back(cfd::format_text(
        "time.max_steps = %ld ended the run at t = %.6e s, before time.t_end = %.6e s",
        settings_.max_steps, solver_.time(), settings_.t_end));
    if (solver_.rank() == 0) std::cerr << "cfddem: warning: " << warnings_.back() << "\n";
  }

  // The LIGGGHTS timestep must fit into the gas step the CFL condition allows.
  void require_dem_step_within(double dt_cfl) const {
    const double dt_dem = dem_->dem_time_step();
    if (dt_dem > dt_cfl * (1.0 + 1e-12)) {
      throw std::runtime_error(cfd::format_text(
          "at t = %.6e s the LIGGGHTS timestep %.3e s exceeds the gas step the CFL "
          "condition allows, %.3e s: reduce 'timestep' in the script",
          solver_.time(), dt_dem, dt_cfl));
    }
  }

  // Before the first step: a coupled run whose end lies within half a DEM step of its start
  // would count as done at once and "complete" without a step (also when that step is far
  // beyond the gas step, which the first step would have refused).
  void require_a_coupled_step() const {
    if (!dem_) return;
    require_dem_step_within(solver_.stable_time_step());
    if (reached_t_end()) {
      throw std::runtime_error(
          cfd::format_text("time.t_end = %.6e s is within half a LIGGGHTS timestep (%.3e s) of the "
                           "start: the run would make no step",
                           settings_.t_end, dem_->dem_time_step()));
    }
  }

  // Sub-cycles LIGGGHTS over a whole number N of its fixed steps, N = floor(dt_target / dt_dem)
  // (at least 1), and returns the gas step N dt_dem that keeps both clocks together. dt_target
  // is the CFL step, shortened to meet output times; those are then met to within one DEM step.
  double advance_parcels(double dt_cfl, double dt_target) {
    require_dem_step_within(dt_cfl);
    const double dt_dem = dem_->dem_time_step();
    // A DEM step far below the gas step would make the run crawl (and N overflow an int).
    constexpr double kMaxSubsteps = 1e6;
    if (dt_target / dt_dem > kMaxSubsteps) {
      throw std::runtime_error(cfd::format_text(
          "at t = %.6e s the LIGGGHTS timestep %.3e s is more than %.0e times smaller "
          "than the gas step %.3e s: raise 'timestep' in the script",
          solver_.time(), dt_dem, kMaxSubsteps, dt_target));
    }
    const int substeps =
        std::max(1, static_cast<int>(std::floor(dt_target / dt_dem * (1.0 + 1e-12))));
    dem_->advance_parcels_and_deposit(substeps);
    return substeps * dt_dem;
  }

  void record_particles() {
    const coupling::ParticleStatistics s = dem_->statistics();
    cfd::run_collectively(solver_.comm(), [&] {
      if (particles_ == nullptr) return;
      std::fprintf(particles_, "%.10e,%ld,%.10e,%.10e,%.10e,%.10e,%.10e,%.10e,%.10e,%.10e,%.10e\n",
                   solver_.time(), s.parcels, s.upf, s.dpf, s.u_mean, s.T_mean, s.drag_x_mean,
                   s.pgrad_x_mean, s.contact_x_mean, s.heat_mean, s.re_mean);
      cfd::flush_or_throw(particles_, path("particles.csv"));
    });
  }

  void write_snapshot() {
    last_snapshot_time_ = solver_.time();
    if (dem_) {
      char name[64];
      std::snprintf(name, sizeof name, "parcels_%04d.csv", fields_->snapshots());
      dem_->write_parcel_snapshot(path(name));
    }
    fields_->write(solver_);
  }

  void write_outputs(bool at_start) {
    const double t0 = MPI_Wtime();
    if (at_start) probes_->record(solver_);
    if (at_start && dem_) record_particles();
    if (at_start && row_history_) row_history_->record(solver_);
    if (at_start || solver_.time() != last_snapshot_time_) write_snapshot();
    if (!at_start) cfd::write_centerline(solver_, path("final_centerline.csv"));
    output_seconds_ += MPI_Wtime() - t0;
  }

  void print_progress(double wall) const {
    if (solver_.rank() != 0) return;
    const double fraction = solver_.time() / settings_.t_end;
    const double eta = fraction > 0.0 ? std::max(0.0, wall * (1.0 - fraction) / fraction) : 0.0;
    // A step shortened to reach an output time or t_end says so: on its own it would read as if
    // the stable step had changed. (A coupled step is a whole number of DEM steps below it.)
    char shortened[64] = "";
    const double rounding = dem_ ? dem_->dem_time_step() : 1e-9 * last_cfl_dt_;
    if (last_dt_ < last_cfl_dt_ - rounding)
      std::snprintf(shortened, sizeof shortened, " (shortened; CFL step %.3e s)", last_cfl_dt_);
    std::printf("t = %.6e s (%5.1f %%)  step %ld  dt = %.3e s%s  wall %s  ETA %s\n", solver_.time(),
                100.0 * fraction, solver_.steps(), last_dt_, shortened,
                format_seconds(wall).c_str(), format_seconds(eta).c_str());
    std::fflush(stdout);
  }

  // The gas solver's warnings as they arise (rank 0 prints them; they are the same on all).
  void print_new_solver_warnings() {
    const std::vector<std::string>& found = solver_.warnings();
    for (; solver_warnings_printed_ < found.size(); ++solver_warnings_printed_)
      if (solver_.rank() == 0)
        std::cerr << "cfddem: warning: " << found[solver_warnings_printed_] << "\n";
  }

  // The case file's warnings, then the gas solver's, then the coupling's.
  std::vector<std::string> all_warnings() const {
    std::vector<std::string> warnings = warnings_;
    warnings.insert(warnings.end(), solver_.warnings().begin(), solver_.warnings().end());
    if (dem_) warnings.insert(warnings.end(), dem_->warnings().begin(), dem_->warnings().end());
    return warnings;
  }

  // What can still be said, without the other ranks, when LIGGGHTS stops the process from inside
  // a DEM sub-cycle (exit or MPI_Abort; the gas is then at the start of that gas step). Called
  // from inside LIGGGHTS' fprintf, on the rank that found the error: nothing may escape, and the
  // file is replaced in one rename, should two ranks get here at once.
  void write_stopped_summary(const std::string& status) const noexcept {
    try {
      JsonSummary summary;
      summary.add("status", status);
      summary.add_strings("warnings", all_warnings());
      add_provenance(summary);
      summary.add("started_utc", started_utc_);
      summary.add("cfd_steps", solver_.steps());
      summary.add("t_end", solver_.time());
      const std::string written = path("summary.json.rank" + std::to_string(solver_.rank()));
      summary.write(written);
      std::filesystem::rename(written, path("summary.json"));
    } catch (...) {  // the error itself is on stderr already
    }
  }

  // What the run was made from: the code's version, the case file and the --set assignments.
  void add_provenance(JsonSummary& summary) const {
    summary.add("code_version", settings_.code_version);
    summary.add("case_file", settings_.case_file);
    summary.add_strings("overrides", settings_.overrides);
  }

  // `status`: completed, unphysical: <message> or error: <message>.
  // summary.json's gas budgets: totals at the start and end, the grid, what entered through each
  // side, the sources, and what entered through x_min after the impact (rank 0).
  void add_gas_budgets(JsonSummary& summary, const cfd::ConservedTotals& end,
                       const std::array<cfd::ConservedTotals, 4>& inflow,
                       const cfd::ConservedTotals& sources) const {
    const cfd::Grid& grid = solver_.grid();
    auto add_totals = [&](const std::string& when, const cfd::ConservedTotals& totals) {
      summary.add("gas_mass_" + when, totals.mass);
      summary.add("gas_momentum_x_" + when, totals.momentum_x);
      summary.add("gas_momentum_y_" + when, totals.momentum_y);
      summary.add("gas_energy_" + when, totals.energy);
    };
    add_totals("start", totals_start_);
    add_totals("end", end);
    summary.add("nx", static_cast<long>(grid.nx));
    summary.add("ny", static_cast<long>(grid.ny));
    summary.add("x_min", grid.x_min);
    summary.add("x_max", grid.x_max);
    summary.add("y_min", grid.y_min);
    summary.add("y_max", grid.y_max);
    for (int side = 0; side < 4; ++side) {
      const std::string prefix = std::string("inflow_") + cfd::side_name(side) + "_";
      summary.add(prefix + "mass", inflow[side].mass);
      summary.add(prefix + "momentum_x", inflow[side].momentum_x);
      summary.add(prefix + "momentum_y", inflow[side].momentum_y);
      summary.add(prefix + "energy", inflow[side].energy);
    }
    summary.add("gas_source_momentum_x", sources.momentum_x);
    summary.add("gas_source_momentum_y", sources.momentum_y);
    summary.add("gas_source_energy", sources.energy);
    if (settings_.t_impact >= 0.0) {
      summary.add("t_impact", settings_.t_impact);
      // Energy (and mass) through x_min between t_impact and the end; the kinetic part is the
      // entering mass times |u|^2/2 of the inflow state (zero if x_min is not an inflow).
      const cfd::BoundaryCondition& bc = solver_.config().boundary[cfd::kXMin];
      const double mass_in = inflow[cfd::kXMin].mass - inflow_at_impact_.mass;
      const double half_speed2 = bc.type == cfd::BoundaryType::inflow
                                     ? 0.5 * (bc.state.u * bc.state.u + bc.state.v * bc.state.v)
                                     : 0.0;
      summary.add("energy_in_left_boundary", inflow[cfd::kXMin].energy - inflow_at_impact_.energy);
      summary.add("mass_in_left_boundary", mass_in);
      summary.add("kinetic_energy_flux_in_left_boundary", mass_in * half_speed2);
    }
  }

  // summary.json's parcels and exchange totals of a coupled run (rank 0).
  void add_parcels_and_exchange(JsonSummary& summary,
                                const coupling::ParticleStatistics& particles_end,
                                const coupling::ExchangeTotals& exchange,
                                const coupling::ExchangeTotals& before_impact,
                                const coupling::CouplingTimers& coupling_timers) const {
    summary.add("liggghts_version", dem_->liggghts_version());
    summary.add("dem_steps", dem_->dem_steps());
    summary.add("dem_time_step", dem_->dem_time_step());
    summary.add("parcels_start", particles_start_.parcels);
    summary.add("parcels", particles_end.parcels);
    summary.add("parcel_steps_per_second", static_cast<double>(particles_end.parcels) *
                                               static_cast<double>(dem_->dem_steps()) /
                                               std::max(coupling_timers.dem, 1e-300));
    using Stats = coupling::ParticleStatistics;
    const std::pair<const char*, double Stats::*> at_start_and_end[] = {
        {"momentum_x", &Stats::momentum_x},
        {"momentum_y", &Stats::momentum_y},
        {"pending_drag_impulse_x", &Stats::pending_drag_impulse_x},
        {"pending_drag_impulse_y", &Stats::pending_drag_impulse_y},
        {"pending_pressure_gradient_impulse_x", &Stats::pending_pressure_gradient_impulse_x},
        {"pending_pressure_gradient_impulse_y", &Stats::pending_pressure_gradient_impulse_y},
        {"kinetic_energy", &Stats::kinetic_energy}};
    for (const auto& [name, member] : at_start_and_end) {
      summary.add(std::string("particle_") + name + "_start", particles_start_.*member);
      summary.add(std::string("particle_") + name + "_end", particles_end.*member);
    }
    summary.add("exchange_drag_impulse_x", exchange.drag_impulse_x);
    summary.add("exchange_drag_impulse_y", exchange.drag_impulse_y);
    summary.add("exchange_drag_work", exchange.drag_work);
    summary.add("exchange_pressure_gradient_impulse_x", exchange.pressure_gradient_impulse_x);
    summary.add("exchange_pressure_gradient_impulse_y", exchange.pressure_gradient_impulse_y);
    summary.add("exchange_pressure_gradient_work", exchange.pressure_gradient_work);
    summary.add("exchange_heat", exchange.heat);
    summary.add("alpha_g_clamped_cell_steps", dem_->alpha_g_clamped_cell_steps());
    if (impact_recorded_) {
      summary.add("exchange_drag_work_after_impact", exchange.drag_work - before_impact.drag_work);
      summary.add("exchange_pressure_gradient_work_after_impact",
                  exchange.pressure_gradient_work - before_impact.pressure_gradient_work);
      summary.add("exchange_heat_after_impact", exchange.heat - before_impact.heat);
    }
  }

  void write_summary(const std::string& status) {
    const cfd::ConservedTotals end = solver_.conserved_totals();
    coupling::ParticleStatistics particles_end;
    if (dem_) particles_end = dem_->statistics();
    const coupling::ExchangeTotals exchange =
        (dem_ ? dem_->exchange_totals() : coupling::ExchangeTotals{}).summed_over(solver_.comm());
    const coupling::ExchangeTotals before_impact = exchange_at_impact_.summed_over(solver_.comm());
    const std::array<cfd::ConservedTotals, 4> inflow = solver_.boundary_inflow();
    const cfd::ConservedTotals sources = solver_.source_integral();
    if (solver_.rank() != 0) return;
    const cfd::Grid& grid = solver_.grid();
    const double cells = static_cast<double>(grid.nx) * grid.ny;
    const cfd::GasTimers& timers = solver_.timers();
    JsonSummary summary;
    summary.add("status", status);
    summary.add_strings("warnings", all_warnings());
    add_provenance(summary);
    summary.add("wall_seconds", wall_seconds_);
    summary.add("started_utc", started_utc_);
    if (load_at_start_ >= 0.0) summary.add("load_average_1min_at_start", load_at_start_);
    summary.add("cfd_steps", solver_.steps());
    summary.add("cells", static_cast<long>(cells));
    summary.add("ranks", static_cast<long>(solver_.ranks()));
    summary.add("t_end", solver_.time());
    summary.add("cell_updates_per_second",
                cells * static_cast<double>(solver_.steps() * solver_.stages_per_step()) /
                    std::max(gas_seconds_, 1e-300));
    add_gas_budgets(summary, end, inflow, sources);
    const coupling::CouplingTimers coupling_timers =
        dem_ ? dem_->timers() : coupling::CouplingTimers{};
    if (dem_)
      add_parcels_and_exchange(summary, particles_end, exchange, before_impact, coupling_timers);
    summary.add("wall_seconds_by_phase", {{"setup", setup_seconds_},
                                          {"gas", gas_seconds_},
                                          {"gas_primitives", timers.primitives},
                                          {"gas_halo_exchange", timers.halo},
                                          {"gas_fluxes", timers.fluxes},
                                          {"gas_update", timers.update},
                                          {"dem", coupling_timers.dem},
                                          {"coupling", coupling_timers.coupling},
                                          {"output", output_seconds_}});
    summary.write(path("summary.json"));
  }

  RunSettings settings_;
  cfd::GasSolver solver_;
  std::vector<std::string> warnings_;  // the case file's and the settings' (printed by main)
  size_t solver_warnings_printed_ = 0;
  std::unique_ptr<coupling::DemCoupling> dem_;
  std::unique_ptr<cfd::ProbeRecorder> probes_;
  std::unique_ptr<cfd::FieldWriter> fields_;
  std::unique_ptr<cfd::RowHistory> row_history_;
  bool impact_recorded_ = false;
  // When each output is next due [s]; field_time indexes settings_.field_times.
  struct NextOutputs {
    double probe, field, particles, row;
    size_t field_time;
  } next_{};
  bool last_step_moved_clock_ = true;
  cfd::ConservedTotals inflow_at_impact_;
  coupling::ExchangeTotals exchange_at_impact_;  // this rank's share
  std::FILE* particles_ = nullptr;
  double particle_interval_ = 0.0;
  cfd::ConservedTotals totals_start_;
  coupling::ParticleStatistics particles_start_;
  double setup_seconds_ = 0.0, gas_seconds_ = 0.0, output_seconds_ = 0.0, wall_seconds_ = 0.0,
         last_dt_ = 0.0, last_cfl_dt_ = 0.0;
  std::string started_utc_ = utc_now();
  double load_at_start_ = load_average_1min();
  double last_snapshot_time_ = -1.0;  // of the last field snapshot (none yet: -1)
};

Run::Run(const cfd::GasCase& gas_case, RunSettings settings, const coupling::DemSettings* dem,
         MPI_Comm comm)
    : impl_(std::make_unique<Impl>(gas_case, std::move(settings), dem, comm)) {}
Run::~Run() = default;
std::string Run::run() { return impl_->run(); }

}  // namespace driver
