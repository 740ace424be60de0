#include "coupling/dem_coupling.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>

// clang-format off
#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "fix.h"
#include "input.h"
#include "irregular.h"
#include "lammps.h"
#include "modify.h"
#include "universe.h"
#include "update.h"
// clang-format on

#include "cfd/collective.hpp"
#include "cfd/format.hpp"
#include "cfd/output.hpp"
#include "coupling/liggghts_screen.hpp"
#include "liggghts_fixes/fix_gas_drag.h"
#include "liggghts_fixes/fix_gas_exchange.h"
#include "liggghts_fixes/fix_gas_field.h"
#include "liggghts_fixes/fix_gas_heat_gunn.h"
#include "liggghts_fixes/fix_gas_pressure_gradient.h"
#include "liggghts_fixes/models/sphere.h"
#include "liggghts_fixes/register_fixes.h"

namespace coupling {

namespace {

using Exchange = cfddem::FixGasExchange;  // its exchange columns: Exchange::kSumFx, ...

// Every rank's `local` values, concatenated in rank order: on every rank (Delivery::all) or on
// rank 0 only (empty elsewhere). Collective.
enum class Delivery { all, root };
std::vector<double> gather_doubles(MPI_Comm comm, const std::vector<double>& local,
                                   Delivery delivery) {
  int ranks = 1, rank = 0;
  MPI_Comm_size(comm, &ranks);
  MPI_Comm_rank(comm, &rank);
  const int count = static_cast<int>(local.size());
  std::vector<int> counts(ranks), offsets(ranks);
  if (delivery == Delivery::all) {
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  } else {
    MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  }
  int total = 0;
  for (int r = 0; r < ranks; ++r) offsets[r] = total, total += counts[r];
  std::vector<double> all(delivery == Delivery::all || rank == 0 ? total : 0);
  if (delivery == Delivery::all) {
    MPI_Allgatherv(local.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(),
                   MPI_DOUBLE, comm);
  } else {
    MPI_Gatherv(local.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(),
                MPI_DOUBLE, 0, comm);
  }
  return all;
}

// While LIGGGHTS runs the script for cfddem, an exit() from inside it that no ERROR line
// announced (the script's `quit`) calls *g_silent_exit from an exit handler, so that the run
// still says what stopped it.
std::function<void()>* g_silent_exit = nullptr;

void report_silent_exit() {
  if (g_silent_exit != nullptr) (*g_silent_exit)();
}

class ExitWatch {
 public:
  explicit ExitWatch(std::function<void()>* on_exit) {
    static const int registered = std::atexit(report_silent_exit);
    (void)registered;
    g_silent_exit = on_exit;
  }
  ~ExitWatch() { g_silent_exit = nullptr; }
  ExitWatch(const ExitWatch&) = delete;
  ExitWatch& operator=(const ExitWatch&) = delete;
};

}  // namespace

DemCoupling::DemCoupling(const DemSettings& settings, cfd::GasSolver& solver,
                         const std::string& output_dir,
                         const std::function<void(const std::string&)>& on_liggghts_error)
    : settings_(settings), solver_(solver), output_dir_(output_dir) {
  const std::string screen = output_dir_ + "/liggghts.screen", log = output_dir_ + "/liggghts.log";
  std::vector<std::string> args = {"liggghts", "-log", log, "-screen", screen, "-echo", "log"};
  for (const auto& [name, value] : settings_.variables)
    args.insert(args.end(), {"-var", name, value});
  std::vector<char*> argv;
  argv.reserve(args.size());
  for (auto& arg : args) argv.push_back(arg.data());
  lmp_ = new LAMMPS_NS::LAMMPS(static_cast<int>(argv.size()), argv.data(), solver_.comm());
  // Both replaced, so that a script error is reported as it happens (liggghts_screen.hpp).
  std::shared_ptr<LiggghtsLogTail> log_tail;
  if (lmp_->logfile != nullptr) {
    log_tail = std::make_shared<LiggghtsLogTail>();
    lmp_->logfile = open_liggghts_log(lmp_->logfile, log_tail);
  }
  auto error_reported = std::make_shared<bool>(false);
  screen_ =
      open_liggghts_screen({lmp_->screen, screen, log_tail,
                            [on_liggghts_error, error_reported](const std::string& e) {
                              *error_reported = true;
                              if (on_liggghts_error) on_liggghts_error(e);
                            },
                            [this](const std::string& warning) { warn("LIGGGHTS: " + warning); }});
  lmp_->screen = screen_;
  register_cfddem_fix_styles(lmp_);
  // Slabs in x, like the gas solver's, so that coupling stays rank-local plus halo.
  if (solver_.ranks() > 1) lmp_->input->one("processors * 1 1");
  // The script's `quit` ends the process from inside LIGGGHTS (exit code 1) and says nothing.
  std::function<void()> on_silent_exit = [&, log_tail, error_reported, on_liggghts_error] {
    if (*error_reported || solver_.rank() != 0) return;
    const std::string error = "script '" + settings_.script +
                              "' ended the process without an ERROR" +
                              (log_tail && !log_tail->last_line.empty()
                                   ? " (its log's last line: " + log_tail->last_line + ")"
                                   : std::string()) +
                              ": a script cfddem runs must not 'quit'";
    std::cerr << "cfddem: error: LIGGGHTS " << error << "\n";
    if (on_liggghts_error) on_liggghts_error(error);
  };
  {
    const ExitWatch watch(&on_silent_exit);
    lmp_->input->file(settings_.script.c_str());
  }
  if (log_tail) log_tail->script_read = settings_.script;
  if (lmp_->domain->box_exist == 0)
    throw std::runtime_error("LIGGGHTS script '" + settings_.script +
                             "' did not create a simulation box");
  if (!lmp_->update->timestep_set)
    throw std::runtime_error("LIGGGHTS script '" + settings_.script +
                             "' sets no timestep (LIGGGHTS would take its default, 1e-8 s): add "
                             "'timestep DT'");
  const double dt = lmp_->update->dt;
  if (!(dt > 0.0 && std::isfinite(dt))) {
    std::ostringstream message;
    message << "LIGGGHTS script '" << settings_.script << "': timestep " << dt
            << " s: must be positive";
    throw std::runtime_error(message.str());
  }
  // LIGGGHTS' own verdict on a run without parcels, "Atom types must start from 1", would come
  // from cfddem's first `run 0` and name it. A fix that inserts parcels later reports its types.
  bool inserts_parcels = false;
  for (int k = 0; k < lmp_->modify->nfix; ++k)
    inserts_parcels = inserts_parcels || lmp_->modify->fix[k]->min_type() > 0;
  if (count_parcels() == 0 && !inserts_parcels)
    throw std::runtime_error("LIGGGHTS script '" + settings_.script +
                             "' leaves no parcels (none created, or all deleted) and inserts "
                             "none: a coupled run needs parcels (without [dem] the run is "
                             "gas-only)");
  check_box_against_gas_domain();
  check_parcels_inside_the_box();
  align_decomposition();
  find_fixes();
  check_resolution();
  check_decomposition();
  // With alpha_g feedback the parcels see the gas's own alpha_g (it moves to alpha_g_ over each
  // gas step); without it, the volume fraction of the parcels that the gas does not hold.
  field_ = std::make_unique<CfdGasField>(solver_, settings_.interpolation, settings_.grad_p,
                                         gas_feels_alpha_g() ? solver_.alpha_g() : alpha_g_);
  for (auto* fix : field_fixes_) fix->attach(field_.get());
  deposits_.resize(solver_.rho().size());
  compute_alpha_g();
  if (gas_feels_alpha_g()) solver_.set_alpha_g(alpha_g_);
  record_initial_heights();
  if (settings_.dump_interval > 0.0) {
    // LIGGGHTS reads the dump command's words itself: the path must be one plain word.
    if (output_dir_.find_first_of(" \t\n#$\"'") != std::string::npos)
      throw std::runtime_error("output directory '" + output_dir_ +
                               "' contains a space, tab, #, $ or quote, which LIGGGHTS' dump "
                               "command cannot take: choose another --out / output.dir, or "
                               "dem.dump_interval = 0");
    // An interval longer than any run dumps at its start only (LIGGGHTS' N is an int).
    const double steps = std::round(settings_.dump_interval / dem_time_step());
    write_dump_every(static_cast<long>(std::clamp(steps, 1.0, 2147483647.0)));
  }
}

ExchangeTotals ExchangeTotals::summed_over(MPI_Comm comm) const {
  static_assert(sizeof(ExchangeTotals) == kCount * sizeof(double), "reduced as doubles");
  ExchangeTotals sum = *this;
  MPI_Allreduce(MPI_IN_PLACE, &sum, kCount, MPI_DOUBLE, MPI_SUM, comm);
  return sum;
}

ExchangeTotals& ExchangeTotals::operator+=(const ExchangeTotals& other) {
  drag_impulse_x += other.drag_impulse_x;
  drag_impulse_y += other.drag_impulse_y;
  drag_work += other.drag_work;
  heat += other.heat;
  pressure_gradient_impulse_x += other.pressure_gradient_impulse_x;
  pressure_gradient_impulse_y += other.pressure_gradient_impulse_y;
  pressure_gradient_work += other.pressure_gradient_work;
  return *this;
}

DemCoupling::~DemCoupling() {
  delete lmp_;
  std::fclose(screen_);  // LIGGGHTS leaves its screen open
}

double DemCoupling::dem_time_step() const { return lmp_->update->dt; }

std::string DemCoupling::liggghts_version() const { return lmp_->universe->version; }

CouplingTimers DemCoupling::timers() const {
  const double sampling = field_->seconds();
  return CouplingTimers{timers_.dem - sampling, timers_.coupling + sampling};
}

void DemCoupling::find_fixes() {
  LAMMPS_NS::Modify* modify = lmp_->modify;
  for (int k = 0; k < modify->nfix; ++k) {
    LAMMPS_NS::Fix* fix = modify->fix[k];
    const std::string style = fix->style, id = fix->id;
    if (style == "gas/field/prescribed")
      throw std::runtime_error("LIGGGHTS script '" + settings_.script + "': fix " + id +
                               " is gas/field/prescribed; a coupled run needs gas/field/external");
    if (style == "gas/field/external")
      field_fixes_.push_back(cfddem::FixGasField::find(lmp_, id.c_str()));
    // The coupling takes one fix of each gas style (the exchange it deposits is theirs).
    const auto take = [&](auto*& slot) {
      if (slot != nullptr)
        throw std::runtime_error("LIGGGHTS script '" + settings_.script + "': more than one " +
                                 style + " fix (" + slot->id + ", " + id +
                                 "): a coupled run deposits the exchange of one fix of each gas "
                                 "style; give one fix the union of their groups");
      slot = dynamic_cast<std::remove_reference_t<decltype(slot)>>(fix);
    };
    if (style == "gas/drag") take(drag_);
    if (style == "gas/pressure_gradient") take(pressure_gradient_);
    if (style == "gas/heat/gunn") take(heat_);
  }
  if (field_fixes_.empty())
    throw std::runtime_error("LIGGGHTS script '" + settings_.script +
                             "' has no gas/field/external fix: the parcels cannot see the gas");
  // The parcels' n_z (their volume in the gas, the budgets) is the field fix's.
  if (field_fixes_.size() > 1)
    throw std::runtime_error("LIGGGHTS script '" + settings_.script +
                             "': more than one gas/field/external fix (the coupling has one gas)");
  // With alpha_g in the gas equations the gas already feels -alpha_g grad p, the rest of -grad p
  // being the parcels' -V_p grad p: without the fix that share is lost (docs/coupling.md). With
  // the reaction deposited the share is taken back out of the gas, which then feels grad p whole.
  if (pressure_gradient_ == nullptr && settings_.two_way && settings_.alpha_g_feedback &&
      !settings_.deposit_pressure_gradient)
    warn("LIGGGHTS script '" + settings_.script +
         "' has no gas/pressure_gradient fix while dem.alpha_g_feedback = true: the gas feels "
         "alpha_g grad p, the parcels not their share V_p grad p, so gas + parcel momentum is not "
         "conserved (dem.alpha_g_feedback = false is the consistent model without it)");
}

void DemCoupling::warn(const std::string& text) {
  warnings_.push_back(text);
  if (solver_.rank() == 0) std::cerr << "cfddem: warning: " << text << "\n";
}

void DemCoupling::check_resolution() const {
  double radius_max = 0.0;
  for (int i = 0; i < lmp_->atom->nlocal; ++i)
    radius_max = std::max(radius_max, lmp_->atom->radius[i]);
  MPI_Allreduce(MPI_IN_PLACE, &radius_max, 1, MPI_DOUBLE, MPI_MAX, solver_.comm());
  const cfd::Grid& grid = solver_.grid();
  const double h = grid.is_1d() ? grid.dx() : std::min(grid.dx(), grid.dy());
  // Unresolved particles (UDPM): a cell must be larger than a particle, sqrt(2) h > d_p.
  if (std::sqrt(2.0) * h <= 2.0 * radius_max) {
    std::ostringstream message;
    message << "grid too fine for unresolved particles: sqrt(2) * cell size = "
            << std::sqrt(2.0) * h << " m <= particle diameter " << 2.0 * radius_max
            << " m (coarsen grid.nx/grid.ny or use smaller particles)";
    throw std::runtime_error(message.str());
  }
}

void DemCoupling::stop_if_unreachable(long unreachable) const {
  // A parcel inside the gas domain but beyond this rank's slab and halo cannot deposit: stop on
  // every rank rather than lose what it carries.
  MPI_Allreduce(MPI_IN_PLACE, &unreachable, 1, MPI_LONG, MPI_SUM, solver_.comm());
  if (unreachable > 0)
    throw std::runtime_error(
        "at t = " + cfd::format_number(solver_.time()) + " s, " + std::to_string(unreachable) +
        " parcels are beyond their rank's gas slab and halo (LIGGGHTS sub-domains do not "
        "match the gas slabs)");
}

void DemCoupling::align_decomposition() {
  // LIGGGHTS cuts its box evenly by default; move its cuts onto the gas slab boundaries (which may
  // be uneven, parallel.x_cuts) and send the parcels to their new owners.
  if (solver_.ranks() == 1) return;
  if (lmp_->comm->procgrid[0] != solver_.ranks())
    throw std::runtime_error(
        "LIGGGHTS script '" + settings_.script +
        "': the processor grid must be slabs in x ('processors * 1 1', set by cfddem)");
  const cfd::Grid& grid = solver_.grid();
  const double box_lo = lmp_->domain->boxlo[0], box_length = lmp_->domain->prd[0];
  for (int r = 1; r < solver_.ranks(); ++r) {
    const double cut = grid.x_min + solver_.slab_of(r).i_begin * grid.dx();
    lmp_->comm->xsplit[r] = std::clamp((cut - box_lo) / box_length, 0.0, 1.0);
  }
  // As LAMMPS' balance command does: owners are then found from xsplit, not by division.
  lmp_->comm->uniform = 0;
  lmp_->domain->set_local_box();
  LAMMPS_NS::Irregular irregular(lmp_);
  irregular.migrate_atoms();
}

void DemCoupling::check_box_against_gas_domain() const {
  // A parcel outside the gas domain would feel the gas (sampled at the nearest cell) while its
  // reaction had no cell to go to: the exchange would no longer be what the gas gives up.
  // A shrink-wrapped side would let the box, and the parcels, grow out of the gas domain later.
  for (int dim = 0; dim < 2; ++dim)
    for (int side = 0; side < 2; ++side)
      if (lmp_->domain->boundary[dim][side] >= 2)
        throw std::runtime_error("LIGGGHTS script '" + settings_.script + "': boundary " +
                                 (dim == 0 ? "x" : "y") +
                                 " is shrink-wrapped (s or m): the box could grow beyond the gas "
                                 "domain; use f (parcels leaving it are lost) or p");
  const cfd::Grid& grid = solver_.grid();
  const double* lo = lmp_->domain->boxlo;
  const double* hi = lmp_->domain->boxhi;
  const double tolerance_x = 1e-9 * (grid.x_max - grid.x_min);
  const double tolerance_y = 1e-9 * (grid.y_max - grid.y_min);
  if (lo[0] < grid.x_min - tolerance_x || hi[0] > grid.x_max + tolerance_x ||
      lo[1] < grid.y_min - tolerance_y || hi[1] > grid.y_max + tolerance_y) {
    std::ostringstream message;
    message << "LIGGGHTS script '" << settings_.script << "': the box x [" << lo[0] << ", " << hi[0]
            << "], y [" << lo[1] << ", " << hi[1] << "] extends beyond the gas domain x ["
            << grid.x_min << ", " << grid.x_max << "], y [" << grid.y_min << ", " << grid.y_max
            << "]: parcels there would feel the gas but the gas not them; make the box lie "
               "within the gas domain";
    throw std::runtime_error(message.str());
  }
  // A side periodic in LIGGGHTS alone would move parcels across a gas that does not wrap there;
  // periodic in both, the box must span the gas domain so that both wrap at the same place.
  for (int dim = 0; dim < 2; ++dim) {
    // A gas of one row (1-D) is uniform in y: parcels may wrap there wherever they like.
    if (lmp_->domain->periodicity[dim] == 0 || (dim == 1 && grid.is_1d())) continue;
    const char* axis = dim == 0 ? "x" : "y";
    const bool gas_periodic = solver_.config().boundary[dim == 0 ? cfd::kXMin : cfd::kYMin].type ==
                              cfd::BoundaryType::periodic;
    const double gas_lo = dim == 0 ? grid.x_min : grid.y_min;
    const double gas_hi = dim == 0 ? grid.x_max : grid.y_max;
    const double tolerance = dim == 0 ? tolerance_x : tolerance_y;
    std::ostringstream message;
    message << "LIGGGHTS script '" << settings_.script << "': boundary " << axis
            << " is periodic (p) ";
    if (!gas_periodic) {
      message << "but the gas's " << axis << " sides are not (boundary." << axis
              << "_min/max): parcels would jump across the gas; use f, or make both periodic";
      throw std::runtime_error(message.str());
    }
    if (std::abs(lo[dim] - gas_lo) > tolerance || std::abs(hi[dim] - gas_hi) > tolerance) {
      message << "but the box's " << axis << " [" << lo[dim] << ", " << hi[dim]
              << "] is not the periodic gas domain's [" << gas_lo << ", " << gas_hi
              << "]: both must wrap at the same place";
      throw std::runtime_error(message.str());
    }
  }
}

void DemCoupling::check_parcels_inside_the_box() const {
  // Outside a non-periodic side LIGGGHTS deletes a parcel at cfddem's first `run 0`, silently
  // (`lost ignore`): a script that created or moved its parcels out of the box ran without them.
  const double* lo = lmp_->domain->boxlo;
  const double* hi = lmp_->domain->boxhi;
  long outside = 0;
  for (int i = 0; i < lmp_->atom->nlocal; ++i) {
    const double* x = lmp_->atom->x[i];
    for (int dim = 0; dim < 3; ++dim)
      if (lmp_->domain->periodicity[dim] == 0 && (x[dim] < lo[dim] || x[dim] > hi[dim])) {
        ++outside;
        break;
      }
  }
  MPI_Allreduce(MPI_IN_PLACE, &outside, 1, MPI_LONG, MPI_SUM, solver_.comm());
  if (outside > 0)
    throw std::runtime_error("LIGGGHTS script '" + settings_.script + "': " +
                             std::to_string(outside) + " of " + std::to_string(count_parcels()) +
                             " parcels lie outside the box across a non-periodic side, where "
                             "LIGGGHTS would delete them at the set-up");
}

void DemCoupling::check_decomposition() const {
  // Each rank's LIGGGHTS sub-domain must lie within its gas slab plus the half cell that the
  // stencils can reach beyond it, else parcels would need gas data from another rank.
  const cfd::Grid& grid = solver_.grid();
  const double slab_lo = grid.x_min + solver_.slab().i_begin * grid.dx();
  const double slab_hi = slab_lo + solver_.slab().nx_local * grid.dx();
  const double* sublo = lmp_->domain->sublo;
  const double* subhi = lmp_->domain->subhi;
  const bool first = solver_.rank() == 0, last = solver_.rank() == solver_.ranks() - 1;
  int bad = ((!first && sublo[0] < slab_lo - 0.5 * grid.dx()) ||
             (!last && subhi[0] > slab_hi + 0.5 * grid.dx()))
                ? 1
                : 0;
  MPI_Allreduce(MPI_IN_PLACE, &bad, 1, MPI_INT, MPI_MAX, solver_.comm());
  if (bad != 0) {
    std::ostringstream message;
    message << "LIGGGHTS sub-domains do not match the gas slabs (rank " << solver_.rank()
            << ": LIGGGHTS x in [" << sublo[0] << ", " << subhi[0] << "], gas slab [" << slab_lo
            << ", " << slab_hi
            << "]): give the LIGGGHTS box the gas domain's x extent and keep 'processors * 1 1'";
    throw std::runtime_error(message.str());
  }
}

bool DemCoupling::add_to_deposits(int i, double fx, double fy, double power) {
  const StencilBuilder& stencils = field_->stencils();
  const double* x = lmp_->atom->x[i];
  if (stencils.beyond_a_non_periodic_side(x[0], x[1])) return true;
  const auto [px, py] = stencils.onto_the_domain(x[0], x[1]);  // where it sampled the gas
  CellStencil stencil;
  if (!stencils.build(px, py, stencil)) return false;
  deposits_.add(stencil,
                field_fixes_[0]->nz(i) * cfddem::models::sphere_volume(lmp_->atom->radius[i]), fx,
                fy, power);
  return true;
}

void DemCoupling::compute_alpha_g() {
  // At the start: a deposit of the parcels' volume alone.
  const double t0 = MPI_Wtime();
  deposits_.clear();
  long unreachable = 0;
  for (int i = 0; i < lmp_->atom->nlocal; ++i) unreachable += !add_to_deposits(i, 0.0, 0.0, 0.0);
  stop_if_unreachable(unreachable);
  solver_.fold_ghost_deposits(deposits_.particle_volume);
  alpha_g_from_parcel_volume();
  timers_.coupling += MPI_Wtime() - t0;
}

void DemCoupling::alpha_g_from_parcel_volume() {
  // alpha_g = 1 - sum(n_z V_p w) / V_cell (eq. 24), held at the close-packing floor.
  const cfd::Grid& grid = solver_.grid();
  alpha_g_.assign(solver_.rho().size(), 1.0);
  const double cell_volume = grid.cell_volume();
  long clamped = 0;
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < solver_.slab().nx_local; ++i) {
      const int c = solver_.index(i, j);
      const double alpha = 1.0 - deposits_.particle_volume[c] / cell_volume;
      if (alpha < settings_.alpha_g_min) ++clamped;
      alpha_g_[c] = std::max(settings_.alpha_g_min, alpha);
    }
  if (!gas_feels_alpha_g()) solver_.fill_ghosts(alpha_g_);  // else the parcels see the gas's
  MPI_Allreduce(MPI_IN_PLACE, &clamped, 1, MPI_LONG, MPI_SUM, solver_.comm());
  if (clamped > 0 && clamped_cell_steps_ == 0) {
    std::ostringstream text;
    text << "t = " << std::scientific << std::setprecision(6) << solver_.time()
         << " s: alpha_g below the close-packing limit " << std::fixed << std::setprecision(3)
         << settings_.alpha_g_min << " in " << clamped
         << " cells, held at the limit (warned once; summary.json counts "
            "alpha_g_clamped_cell_steps)";
    warn(text.str());
  }
  clamped_cell_steps_ += clamped;
}

void DemCoupling::start() {
  const double t0 = MPI_Wtime();
  lmp_->input->one("run 0 post no");
  timers_.dem += MPI_Wtime() - t0;
  parcels_ = count_parcels();
}

long DemCoupling::count_parcels() const {
  long parcels = lmp_->atom->nlocal;
  MPI_Allreduce(MPI_IN_PLACE, &parcels, 1, MPI_LONG, MPI_SUM, solver_.comm());
  return parcels;
}

void DemCoupling::warn_once_if_parcels_lost() {
  if (warned_parcels_lost_) return;  // no count needed any more
  const long parcels = count_parcels();
  if (parcels < parcels_) {
    std::ostringstream text;
    text << "t = " << std::scientific << std::setprecision(6) << solver_.time()
         << " s: " << parcels_ - parcels << (parcels_ - parcels == 1 ? " parcel" : " parcels")
         << " fewer in LIGGGHTS after this gas step (net: left through an f side, or deleted by "
            "the script; warned once; summary.json has parcels_start and parcels)";
    warn(text.str());
    warned_parcels_lost_ = true;
  }
  parcels_ = parcels;
}

void DemCoupling::stop_if_drag_unstable(int substeps) const {
  if (drag_ == nullptr) return;
  // gas/drag records, per rank, where a refresh of the sub-cycle first found a parcel beyond its
  // stability limit (the worst of that block), also one that has since left the box. The report
  // is of the rank where it happened first.
  const cfddem::FixGasDrag::Instability found = drag_->instability();
  drag_->clear_instability();
  struct {
    double step;
    int rank;
  } first = {found.found ? static_cast<double>(found.step) : HUGE_VAL, solver_.rank()};
  MPI_Allreduce(MPI_IN_PLACE, &first, 1, MPI_DOUBLE_INT, MPI_MINLOC, solver_.comm());
  if (first.step == HUGE_VAL) return;
  cfd::run_collectively<cfd::UnphysicalState>(solver_.comm(), [&] {
    if (solver_.rank() != first.rank) return;
    const auto first_step = static_cast<double>(lmp_->update->ntimestep - substeps);
    const double t = solver_.time() + (first.step - first_step) * dem_time_step();
    throw std::runtime_error(cfd::format_text(
        "at t = %.6e s the drag on parcel %ld at (x, y) = (%.6g, %.6g) m is beyond the "
        "stability limit of its explicit integration: dt K/m_p = %.3g >= 2 (dt = %.3g "
        "s): reduce 'timestep' in the LIGGGHTS script",
        t, found.tag, found.x[0], found.x[1], found.stability_number, dem_time_step()));
  });
}

void DemCoupling::advance_parcels_and_deposit(int substeps) {
  const double t0 = MPI_Wtime();
  for (auto* fix : field_fixes_) fix->gas_updated();  // the gas has moved on since last call
  // start() did the set-up; every sub-cycle continues the same LIGGGHTS run.
  const std::string command = "run " + std::to_string(substeps) + " pre no post no";
  lmp_->input->one(command.c_str());
  dem_steps_ += substeps;
  timers_.dem += MPI_Wtime() - t0;
  warn_once_if_parcels_lost();
  deposit(substeps);
}

void DemCoupling::deposit(int substeps) {
  const double t0 = MPI_Wtime();
  const cfd::Grid& grid = solver_.grid();
  LAMMPS_NS::Atom* atom = lmp_->atom;
  const double dt_dem = dem_time_step(), dt_cfd = substeps * dt_dem;
  deposits_.clear();
  ExchangeTotals step_totals;
  long unreachable = 0;
  for (int i = 0; i < atom->nlocal; ++i) {
    // Sums over the sub-steps of n_z x (per-step force, work, heat): the mean over the gas step
    // is the sum / substeps, the transferred impulse or energy the sum x dt_dem.
    double fx = 0.0, fy = 0.0, power = 0.0;
    if (drag_ != nullptr) {
      const double* e = drag_->exchange_row(i);
      fx = e[Exchange::kSumFx], fy = e[Exchange::kSumFy], power = e[Exchange::kSumWork];
      step_totals.drag_impulse_x += e[Exchange::kSumFx] * dt_dem;
      step_totals.drag_impulse_y += e[Exchange::kSumFy] * dt_dem;
      step_totals.drag_work += e[Exchange::kSumWork] * dt_dem;
    }
    if (pressure_gradient_ != nullptr) {
      const double* e = pressure_gradient_->exchange_row(i);
      // With alpha_g feedback the alpha_g grad p term is its reaction (or, deposited, the force
      // replaces that term's share phi grad p; its work stays with -p d(alpha_g)/dt); without
      // feedback (alpha_g = 1) the gas must give up force and work like the drag.
      if (!settings_.alpha_g_feedback)
        fx += e[Exchange::kSumFx], fy += e[Exchange::kSumFy], power += e[Exchange::kSumWork];
      else if (settings_.deposit_pressure_gradient)
        fx += e[Exchange::kSumFx], fy += e[Exchange::kSumFy];
      step_totals.pressure_gradient_impulse_x += e[Exchange::kSumFx] * dt_dem;
      step_totals.pressure_gradient_impulse_y += e[Exchange::kSumFy] * dt_dem;
      step_totals.pressure_gradient_work += e[Exchange::kSumWork] * dt_dem;
    }
    if (heat_ != nullptr) {
      const double q = heat_->exchange_row(i)[Exchange::kSumQ];
      power += q;
      step_totals.heat += q * dt_dem;
    }
    // The gas loses what the parcels gained (in one-way coupling the sources are not applied).
    unreachable += !add_to_deposits(i, -fx / substeps, -fy / substeps, -power / substeps);
  }
  stop_if_unreachable(unreachable);
  stop_if_drag_unstable(substeps);
  for (cfddem::FixGasExchange* fix :
       std::array<cfddem::FixGasExchange*, 3>{drag_, pressure_gradient_, heat_})
    if (fix != nullptr) fix->reset_exchange();
  totals_ += step_totals;  // per gas step first, then into the run's totals (less round-off)
  deposits_.fold(solver_);
  alpha_g_from_parcel_volume();
  if (settings_.two_way) {
    const double inv_volume = 1.0 / grid.cell_volume();
    const std::vector<double>& alpha_now = solver_.alpha_g();
    std::vector<double>& mx = solver_.momentum_source_x();
    std::vector<double>& my = solver_.momentum_source_y();
    std::vector<double>& energy = solver_.energy_source();
    std::vector<double>& alpha_rate = solver_.alpha_g_rate();
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < solver_.slab().nx_local; ++i) {
        const int c = solver_.index(i, j);
        mx[c] = deposits_.force_x[c] * inv_volume;
        my[c] = deposits_.force_y[c] * inv_volume;
        energy[c] = deposits_.power[c] * inv_volume;
        alpha_rate[c] = gas_feels_alpha_g() ? (alpha_g_[c] - alpha_now[c]) / dt_cfd : 0.0;
      }
    if (settings_.deposit_pressure_gradient && gas_feels_alpha_g())
      subtract_phi_grad_p(solver_, mx, my);
  }
  timers_.coupling += MPI_Wtime() - t0;
}

const double* DemCoupling::parcel_temperatures() const {
  return heat_ ? heat_->temperature() : nullptr;
}

DemCoupling::ParcelRow DemCoupling::parcel_row(int i, const double* temperature) const {
  // This step's per-real-particle values from the fixes' per-atom arrays.
  ParcelRow row;
  row.drag_x = drag_ ? drag_->array_atom[i][cfddem::FixGasDrag::kFx] : 0.0;
  row.pgrad_x = pressure_gradient_
                    ? pressure_gradient_->array_atom[i][cfddem::FixGasPressureGradient::kFx]
                    : 0.0;
  // What the parcel felt in x besides the gas forces: contacts (gravity acts along y).
  row.contact_x = lmp_->atom->f[i][0] - row.drag_x - row.pgrad_x;
  row.heat = heat_ ? heat_->array_atom[i][cfddem::FixGasHeatGunn::kQ] : 0.0;
  // Re is gas/drag's column; without the fix there is none (gas/heat/gunn does not output it).
  row.re = drag_ ? drag_->array_atom[i][cfddem::FixGasDrag::kRe]
                 : std::numeric_limits<double>::quiet_NaN();
  row.T = temperature ? temperature[i] : std::numeric_limits<double>::quiet_NaN();
  return row;
}

void DemCoupling::record_initial_heights() {
  // Every rank keeps all initial heights, indexed by atom ID: parcels migrate between ranks.
  LAMMPS_NS::Atom* atom = lmp_->atom;
  std::vector<double> local;
  for (int i = 0; i < atom->nlocal; ++i)
    local.insert(local.end(), {static_cast<double>(atom->tag[i]), atom->x[i][1]});
  const std::vector<double> all = gather_doubles(solver_.comm(), local, Delivery::all);
  const int total = static_cast<int>(all.size());
  double max_id = 0.0;
  for (int k = 0; k < total; k += 2) max_id = std::max(max_id, all[k]);
  initial_y_by_id_.assign(static_cast<size_t>(max_id) + 1,
                          std::numeric_limits<double>::quiet_NaN());
  for (int k = 0; k < total; k += 2) initial_y_by_id_[static_cast<size_t>(all[k])] = all[k + 1];
}

void DemCoupling::write_parcel_snapshot(const std::string& path) const {
  constexpr int kColumns = 12;
  LAMMPS_NS::Atom* atom = lmp_->atom;
  std::vector<double> local;
  local.reserve(static_cast<size_t>(kColumns) * atom->nlocal);
  const double* temperature = parcel_temperatures();
  for (int i = 0; i < atom->nlocal; ++i) {
    const ParcelRow row = parcel_row(i, temperature);
    const auto id = static_cast<size_t>(atom->tag[i]);
    const double y0 = id < initial_y_by_id_.size() ? initial_y_by_id_[id]
                                                   : std::numeric_limits<double>::quiet_NaN();
    local.insert(local.end(),
                 {static_cast<double>(id), atom->x[i][0], atom->x[i][1], y0, atom->v[i][0],
                  atom->v[i][1], row.T, row.drag_x, row.pgrad_x, row.contact_x, row.heat, row.re});
  }
  const std::vector<double> all = gather_doubles(solver_.comm(), local, Delivery::root);
  const int total = static_cast<int>(all.size());
  cfd::run_collectively(solver_.comm(), [&] {
    if (solver_.rank() != 0) return;
    std::FILE* file = std::fopen(path.c_str(), "w");
    if (file == nullptr) throw std::runtime_error(path + ": cannot open for writing");
    std::fprintf(file, "id,x,y,y0,vx,vy,T,drag_x,pgrad_x,contact_x,heat,re\n");
    for (int k = 0; k < total; k += kColumns) {
      std::fprintf(file, "%ld", static_cast<long>(all[k]));
      for (int c = 1; c < kColumns; ++c) std::fprintf(file, ",%.8e", all[k + c]);
      std::fprintf(file, "\n");
    }
    cfd::close_or_throw(file, path);
  });
}

ParticleStatistics DemCoupling::statistics() const {
  LAMMPS_NS::Atom* atom = lmp_->atom;
  // n_z-weighted sums, so that means are per real particle.
  enum {
    kWeight,
    kU,
    kT,
    kDrag,
    kPgrad,
    kContact,
    kHeat,
    kRe,
    kPx,
    kPy,
    kKe,
    kDragY,
    kPgradY,
    kCount
  };
  double sums[kCount] = {};
  double upf = std::numeric_limits<double>::max(), dpf = -upf;
  const double* temperature = parcel_temperatures();
  for (int i = 0; i < atom->nlocal; ++i) {
    const double nz = field_fixes_[0]->nz(i), m = atom->rmass[i];
    const double* v = atom->v[i];
    const ParcelRow row = parcel_row(i, temperature);
    sums[kWeight] += nz;
    sums[kU] += nz * v[0];
    sums[kT] += nz * row.T;
    sums[kDrag] += nz * row.drag_x;
    sums[kPgrad] += nz * row.pgrad_x;
    sums[kContact] += nz * row.contact_x;
    sums[kHeat] += nz * row.heat;
    sums[kRe] += nz * row.re;
    sums[kPx] += nz * m * v[0];
    sums[kPy] += nz * m * v[1];
    sums[kKe] += 0.5 * nz * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (drag_ != nullptr) sums[kDragY] += nz * drag_->array_atom[i][cfddem::FixGasDrag::kFy];
    if (pressure_gradient_ != nullptr)
      sums[kPgradY] += nz * pressure_gradient_->array_atom[i][cfddem::FixGasPressureGradient::kFy];
    upf = std::min(upf, atom->x[i][0]);
    dpf = std::max(dpf, atom->x[i][0]);
  }
  const long parcels = count_parcels();
  MPI_Comm comm = solver_.comm();
  MPI_Allreduce(MPI_IN_PLACE, sums, kCount, MPI_DOUBLE, MPI_SUM, comm);
  MPI_Allreduce(MPI_IN_PLACE, &upf, 1, MPI_DOUBLE, MPI_MIN, comm);
  MPI_Allreduce(MPI_IN_PLACE, &dpf, 1, MPI_DOUBLE, MPI_MAX, comm);
  ParticleStatistics s;
  s.parcels = parcels;
  const double w =
      sums[kWeight] > 0.0 ? 1.0 / sums[kWeight] : std::numeric_limits<double>::quiet_NaN();
  // No parcels left: no fronts (not the reduction's +-DBL_MAX).
  if (parcels == 0) upf = dpf = std::numeric_limits<double>::quiet_NaN();
  s.upf = upf, s.dpf = dpf;
  s.u_mean = sums[kU] * w, s.T_mean = sums[kT] * w, s.drag_x_mean = sums[kDrag] * w;
  s.pgrad_x_mean = sums[kPgrad] * w, s.contact_x_mean = sums[kContact] * w;
  s.heat_mean = sums[kHeat] * w, s.re_mean = sums[kRe] * w;
  s.momentum_x = sums[kPx], s.momentum_y = sums[kPy], s.kinetic_energy = sums[kKe];
  s.pending_drag_impulse_x = 0.5 * dem_time_step() * sums[kDrag];
  s.pending_drag_impulse_y = 0.5 * dem_time_step() * sums[kDragY];
  s.pending_pressure_gradient_impulse_x = 0.5 * dem_time_step() * sums[kPgrad];
  s.pending_pressure_gradient_impulse_y = 0.5 * dem_time_step() * sums[kPgradY];
  return s;
}

void DemCoupling::write_dump_every(long dem_steps) {
  std::string command = "dump cfddem_parcels all custom " + std::to_string(dem_steps) + " " +
                        output_dir_ + "/parcels_*.dump id type x y z vx vy vz radius";
  if (heat_ != nullptr) command += " f_Temp";
  lmp_->input->one(command.c_str());
}

}  // namespace coupling
