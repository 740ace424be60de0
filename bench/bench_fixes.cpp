// Cost of the gas–parcel fixes inside LIGGGHTS: parcel-steps per second of a 2-D granular
// system (Table 1 linear spring–dashpot, gravity, nve/sphere) without gas fixes and with
// gas/field/prescribed + gas/drag + gas/pressure_gradient + gas/heat/gunn (coefficients refreshed
// every 1, 2, 5, 10, 20, 50 and 100 steps), for 3000 and 30000 parcels, the two systems run
// alternately in the same process (cost_percent = median extra time per step); and each fix on
// its own, every step (BM_EachFixCost). Built from liggghts_fixes/CMakeLists.txt.
//
// The gas's pressure gradient holds the parcels against its drag (a fixed bed), so with the gas
// the parcels keep the velocities they have without it: otherwise the gas accelerates them, the
// neighbour lists are rebuilt more and more often as the benchmark runs, and that extra DEM work
// (≈ 13 % of the DEM step) would be counted as the fixes' cost.
//   build/bench_fixes [--benchmark_repetitions=3]
#include <benchmark/benchmark.h>
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

// clang-format off
#include "atom.h"
#include "input.h"
#include "lammps.h"
// clang-format on

#include "liggghts_fixes/fix_gas_field_prescribed.h"
#include "liggghts_fixes/models/drag_models.h"
#include "liggghts_fixes/register_fixes.h"

namespace {

constexpr int kStepsPerIteration = 100;
constexpr double kParcelDiameter = 0.0009;
constexpr const char* kGas = "u 302.4 0 0 p 308900 T 419 alpha_g 0.8 nz 1447";
constexpr const char* kGasAtRest = "u 0 0 0 p 308900 T 419 alpha_g 0.8 nz 1447";

// ∂p/∂x at which the pressure-gradient force -V_p ∇p cancels the drag on a parcel at rest in the
// gas of field fix `id` (gas/drag's defaults: law ling, phi_cap 0.3).
double holding_pressure_gradient(LAMMPS_NS::LAMMPS* lmp, const char* id) {
  namespace models = cfddem::models;
  const auto* field =
      dynamic_cast<cfddem::FixGasFieldPrescribed*>(cfddem::FixGasField::find(lmp, id));
  const cfddem::GasAtPoint& gas = field->prescribed().state_at_reference();
  models::DragInput in;
  in.rho_g = gas.rho;
  in.mu_g = gas.mu;
  in.sound_speed = gas.sound_speed;
  in.alpha_g = gas.alpha_g;
  in.diameter = kParcelDiameter;
  for (int k = 0; k < 3; ++k) in.u_rel[k] = gas.u[k];
  const double drag = models::drag_force(models::DragLaw::ling, in, 0.3).force[0];
  const double volume = M_PI / 6.0 * kParcelDiameter * kParcelDiameter * kParcelDiameter;
  return drag / volume;
}

// Which gas fixes a system has.
enum class Fixes { none, all_three, drag, pressure_gradient, heat };
const char* label(Fixes f) {
  switch (f) {
    case Fixes::none:
      return "no gas fix";
    case Fixes::all_three:
      return "drag+pgrad+heat";
    case Fixes::drag:
      return "drag";
    case Fixes::pressure_gradient:
      return "pgrad";
    case Fixes::heat:
      return "heat";
  }
  return "";
}

// The lattice with the given gas fixes, coefficients refreshed every `every` steps. All three on
// the fixed bed; one alone in gas at rest (drag then only damps the jitter, by < 0.1 % over a
// benchmark, and the pressure gradient is zero), so that the parcels move as without gas.
std::unique_ptr<LAMMPS_NS::LAMMPS> make_system(int parcels, Fixes fixes, int every) {
  const char* args[] = {"liggghts", "-log", "none", "-screen", "none", "-echo", "none"};
  auto lmp = std::make_unique<LAMMPS_NS::LAMMPS>(7, const_cast<char**>(args), MPI_COMM_WORLD);
  register_cfddem_fix_styles(lmp.get());
  // Square lattice of side n with 1 mm spacing (0.1 mm gaps), jittered so parcels collide.
  const int n = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(parcels))));
  const double side = n * 1.0e-3;
  char box[256];
  std::snprintf(box, sizeof box, "region box block 0 %.6g 0 %.6g -0.0005 0.0005 units box", side,
                side);
  const std::string lines[] = {
      "units si",
      "atom_style granular",
      "atom_modify map array",
      "dimension 2",
      "boundary p p p",
      "newton off",
      "communicate single vel yes",
      box,
      "create_box 1 box",
      "neighbor 0.0002 bin",
      "neigh_modify delay 0",
      "fix m1 all property/global kn peratomtypepair 1 1.0e5",
      "fix m2 all property/global kt peratomtypepair 1 1.0e4",
      "fix m3 all property/global gamman_abs peratomtypepair 1 4.34e-2",
      "fix m4 all property/global gammat_abs peratomtypepair 1 1.46e-2",
      "fix m5 all property/global coefficientFriction peratomtypepair 1 0.6",
      "pair_style gran model hooke/stiffness tangential history absolute_damping on",
      "pair_coeff * *",
      "timestep 1e-7",
      "lattice sq 0.001 origin 0.5 0.5 0",
      "create_atoms 1 box",
      "set group all diameter 0.0009 density 2460",  // kParcelDiameter
      "variable msphere equal 2460*4/3*PI*(0.00045)^3",
      "set group all mass ${msphere}",
      "variable vxj atom normal(0.0,0.5,48271)",
      "variable vyj atom normal(-1.5,0.5,10007)",
      "velocity all set v_vxj v_vyj 0 units box",
      "fix gravi all gravity 9.81 vector 0 -1 0",
      "fix integr all nve/sphere",
      "fix e2d all enforce2d"};
  for (const auto& l : lines) lmp->input->one(l.c_str());
  const std::string e = " every " + std::to_string(every);
  if (fixes == Fixes::all_three) {
    // The field is defined twice: the holding gradient follows from the first one's gas.
    lmp->input->one((std::string("fix gas all gas/field/prescribed ") + kGas).c_str());
    char grad_p[64];
    std::snprintf(grad_p, sizeof grad_p, " grad_p %.17g 0 0",
                  holding_pressure_gradient(lmp.get(), "gas"));
    lmp->input->one("unfix gas");
    lmp->input->one((std::string("fix gas all gas/field/prescribed ") + kGas + grad_p).c_str());
  } else if (fixes != Fixes::none) {
    lmp->input->one((std::string("fix gas all gas/field/prescribed ") + kGasAtRest).c_str());
  }
  if (fixes == Fixes::all_three || fixes == Fixes::drag) {
    lmp->input->one(("fix drag all gas/drag gas" + e).c_str());
  }
  if (fixes == Fixes::all_three || fixes == Fixes::pressure_gradient) {
    lmp->input->one(("fix pgrad all gas/pressure_gradient gas" + e).c_str());
  }
  if (fixes == Fixes::all_three || fixes == Fixes::heat) {
    lmp->input->one(("fix heat all gas/heat/gunn gas cp 840 T0 293" + e).c_str());
  }
  lmp->input->one("run 10");  // neighbour lists, first contacts
  return lmp;
}

double seconds_for(LAMMPS_NS::LAMMPS* lmp, const std::string& command) {
  const auto start = std::chrono::steady_clock::now();
  lmp->input->one(command.c_str());
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The same lattice without and with the gas fixes, run alternately, 100 steps each per
// iteration: a slow spell of this shared machine hits both alike, so the median of the
// iterations' time ratios is a steadier measure of the fixes' cost than two separate benchmarks.
void fix_cost(benchmark::State& state, Fixes fixes, int every) {
  const int requested = static_cast<int>(state.range(0));
  auto bare = make_system(requested, Fixes::none, every);
  auto with_fixes = make_system(requested, fixes, every);
  const auto parcels = static_cast<double>(bare->atom->natoms);
  const std::string run = "run " + std::to_string(kStepsPerIteration) + " pre no post no";
  std::vector<double> ratios;
  double t_bare = 0.0, t_with = 0.0;
  for (auto _ : state) {
    const double a = seconds_for(bare.get(), run);
    const double b = seconds_for(with_fixes.get(), run);
    t_bare += a;
    t_with += b;
    ratios.push_back(b / a);
    state.SetIterationTime(a + b);
  }
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  const double steps = parcels * kStepsPerIteration * static_cast<double>(state.iterations());
  state.counters["parcels"] = parcels;
  state.counters["bare_parcel_steps_per_s"] = steps / t_bare;
  state.counters["fixes_parcel_steps_per_s"] = steps / t_with;
  state.counters["cost_percent"] = 100.0 * (ratios[ratios.size() / 2] - 1.0);
  state.SetLabel(std::string(label(fixes)) + ", every " + std::to_string(every));
}

void BM_FixCost(benchmark::State& state) {
  fix_cost(state, Fixes::all_three, static_cast<int>(state.range(1)));
}

// What each fix costs on its own (every step): for scenes that need only some of the physics.
void BM_EachFixCost(benchmark::State& state) {
  fix_cost(state, static_cast<Fixes>(state.range(1)), 1);
}

}  // namespace

BENCHMARK(BM_FixCost)
    ->ArgsProduct({{3000, 30000}, {1, 2, 5, 10, 20, 50, 100}})
    ->ArgNames({"parcels", "every"})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->MinTime(4.0);
BENCHMARK(BM_EachFixCost)
    ->ArgsProduct({{3000, 30000},
                   {static_cast<int>(Fixes::drag), static_cast<int>(Fixes::pressure_gradient),
                    static_cast<int>(Fixes::heat)}})
    ->ArgNames({"parcels", "fix"})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->MinTime(4.0);

// LIGGGHTS needs MPI, hence our own main instead of benchmark_main.
int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  benchmark::Initialize(&argc, argv);
  const bool bad_arguments = benchmark::ReportUnrecognizedArguments(argc, argv);
  if (!bad_arguments) benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  MPI_Finalize();
  return bad_arguments ? 1 : 0;
}
