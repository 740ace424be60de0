// Cost of the gas–parcel fixes inside LIGGGHTS: parcel-steps per second of a 2-D granular
// system (Table 1 linear spring–dashpot, gravity, nve/sphere) without gas fixes and with
// gas/field/prescribed + gas/drag + gas/pressure_gradient + gas/heat/gunn (coefficients refreshed
// every 1, 2, 5, 10, 20, 50 and 100 steps), for 3000 and 30000 parcels, the two systems run
// alternately in the same process (cost_percent = median extra time per step); each fix on its
// own, every step (BM_EachFixCost); and, as a lower bound, the models' arithmetic alone
// (BM_ArithmeticFloor). Built from liggghts_fixes/CMakeLists.txt.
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
#include "liggghts_fixes/models/heat_models.h"
#include "liggghts_fixes/models/tabulated_models.h"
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
  return drag / models::sphere_volume(0.5 * kParcelDiameter);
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

// A lower bound for the fixes' cost: the models' arithmetic of the three fixes at every step,
// fused into one loop per block of parcels, over one contiguous array per quantity (only
// LIGGGHTS' v and f interleave x, y, z), with the gas already sampled at the parcels and none of
// a fix's bookkeeping (rows, owners, group masks, refresh schedule, per-parcel n_z, migration).
// It calls the models the fixes call, on the lattice's own velocities, and adds the forces to f,
// the exchange sums and the new temperatures; with `outputs:1` it also stores the per-step values
// the fixes output (F, Re, M, K, u_g, Q, Nu, G, T_g, decay). Paired with the bare DEM step like
// BM_FixCost, but run on its own (its arrays keep the caches to themselves): `cost_percent` is
// what that arithmetic alone would add to a DEM step.
template <bool kStoreOutputs>
class FusedArithmetic {
 public:
  FusedArithmetic(const LAMMPS_NS::Atom& atom, const cfddem::GasAtPoint& gas, double cp_particle,
                  double dt, double nz)
      : n_(atom.nlocal), dt_(dt), nz_(nz) {
    v_.assign(atom.v[0], atom.v[0] + 3 * n_);
    f_.assign(3 * n_, 0.0);
    diameter_.resize(n_);
    heat_capacity_.resize(n_);
    for (int i = 0; i < n_; ++i) {
      diameter_[i] = 2.0 * atom.radius[i];
      heat_capacity_[i] = atom.rmass[i] * cp_particle;
    }
    T_p_.assign(n_, 293.0);
    rho_g_.assign(n_, gas.rho);
    mu_g_.assign(n_, gas.mu);
    sound_speed_.assign(n_, gas.sound_speed);
    alpha_g_.assign(n_, gas.alpha_g);
    kappa_g_.assign(n_, gas.kappa);
    T_g_.assign(n_, gas.T);
    for (int k = 0; k < 3; ++k) {
      u_g_[k].assign(n_, gas.u[k]);
      grad_p_[k].assign(n_, gas.grad_p[k]);
    }
    for (auto* column : {&Re_, &M_, &K_, &Q_, &Nu_, &G_, &T_g_out_, &decay_, &exchange_Q_}) {
      column->assign(n_, 0.0);
    }
    for (int k = 0; k < 3; ++k) {
      F_drag_[k].assign(n_, 0.0);
      F_pgrad_[k].assign(n_, 0.0);
      u_g_out_[k].assign(n_, 0.0);
    }
    for (int k = 0; k < 4; ++k) {
      exchange_drag_[k].assign(n_, 0.0);
      exchange_pgrad_[k].assign(n_, 0.0);
    }
  }

  void step() {
    for (int first = 0; first < n_; first += kBlock) block(first, std::min(n_, first + kBlock));
  }

 private:
  static constexpr int kBlock = 64;
  static constexpr double kPhiCap = 0.3;                      // gas/drag's default
  static constexpr double kCbrtPrandtl = 0.8879040017426006;  // 0.7^(1/3): gas/heat/gunn's

  void block(int first, int last) {
    namespace models = cfddem::models;
    const int n = last - first;
    double slip[3][kBlock], Re[kBlock], M[kBlock], Phi[kBlock], Nu[kBlock], cbrt_Pr[kBlock];
    const double* v = v_.data() + 3 * first;
#pragma omp simd
    for (int j = 0; j < n; ++j) {
      const int i = first + j;
      for (int k = 0; k < 3; ++k) slip[k][j] = u_g_[k][i] - v[3 * j + k];
      const double speed =
          std::sqrt(slip[0][j] * slip[0][j] + slip[1][j] * slip[1][j] + slip[2][j] * slip[2][j]);
      Re[j] = models::reynolds_number(rho_g_[i], speed, diameter_[i], mu_g_[i]);
      M[j] = models::mach_number(speed, sound_speed_[i]);
      cbrt_Pr[j] = kCbrtPrandtl;
    }
    models::tabulated_drag_factor().evaluate(models::DragLaw::ling, n, Re, M, Phi);
    models::tabulated_gunn_nusselt().evaluate(n, &alpha_g_[first], Re, cbrt_Pr, Nu);
    double* f = f_.data() + 3 * first;
    double x[kBlock], decay[kBlock];
#pragma omp simd
    for (int j = 0; j < n; ++j) {
      const int i = first + j;
      const double d = diameter_[i];
      const double K = models::drag_coefficient(
          mu_g_[i], d, Phi[j], models::volume_fraction_correction(alpha_g_[i], kPhiCap));
      const double volume = models::sphere_volume(0.5 * d);
      double power_drag = 0.0, power_pgrad = 0.0;
      for (int k = 0; k < 3; ++k) {
        const double F_drag = K * slip[k][j];
        const double F_pgrad = -volume * grad_p_[k][i];
        f[3 * j + k] += F_drag + F_pgrad;
        exchange_drag_[k][i] += nz_ * F_drag;
        exchange_pgrad_[k][i] += nz_ * F_pgrad;
        power_drag += F_drag * v[3 * j + k];
        power_pgrad += F_pgrad * v[3 * j + k];
        if constexpr (kStoreOutputs) {
          F_drag_[k][i] = F_drag;
          F_pgrad_[k][i] = F_pgrad;
          u_g_out_[k][i] = u_g_[k][i];
        }
      }
      exchange_drag_[3][i] += nz_ * power_drag;
      exchange_pgrad_[3][i] += nz_ * power_pgrad;
      const double G = models::heat_conductance(Nu[j], kappa_g_[i], d);
      x[j] = models::relaxation_exponent(G, heat_capacity_[i], dt_);
      if constexpr (kStoreOutputs) {
        Re_[i] = Re[j];
        M_[i] = M[j];
        K_[i] = K;
        Nu_[i] = Nu[j];
        G_[i] = G;
      }
    }
    models::relaxation_decays(n, x, decay);
    const double inv_dt = 1.0 / dt_;
#pragma omp simd
    for (int j = 0; j < n; ++j) {
      const int i = first + j;
      const double T_new = models::relax_temperature(T_p_[i], T_g_[i], decay[j]);
      const double Q = heat_capacity_[i] * (T_new - T_p_[i]) * inv_dt;
      T_p_[i] = T_new;
      exchange_Q_[i] += nz_ * Q;
      if constexpr (kStoreOutputs) {
        Q_[i] = Q;
        T_g_out_[i] = T_g_[i];
        decay_[i] = decay[j];
      }
    }
  }

  int n_;
  double dt_, nz_;
  std::vector<double> v_, f_, diameter_, heat_capacity_, T_p_;
  std::vector<double> rho_g_, u_g_[3], grad_p_[3], mu_g_, sound_speed_, alpha_g_, kappa_g_, T_g_;
  std::vector<double> F_drag_[3], F_pgrad_[3], exchange_drag_[4], exchange_pgrad_[4], exchange_Q_;
  std::vector<double> Re_, M_, K_, u_g_out_[3], Q_, Nu_, G_, T_g_out_, decay_;
};

void BM_ArithmeticFloor(benchmark::State& state) {
  const int requested = static_cast<int>(state.range(0));
  const bool store_outputs = state.range(1) != 0;
  auto bare = make_system(requested, Fixes::none, 1);
  auto with_fixes = make_system(requested, Fixes::all_three, 1);  // for its gas and atoms
  const auto* field = dynamic_cast<cfddem::FixGasFieldPrescribed*>(
      cfddem::FixGasField::find(with_fixes.get(), "gas"));
  const cfddem::GasAtPoint& gas = field->prescribed().state_at_reference();
  const auto& atom = *with_fixes->atom;
  // The benchmark's scripts: cp 840, n_z 1447, dt 1e-7 s.
  FusedArithmetic<false> bare_arithmetic(atom, gas, 840.0, 1e-7, 1447.0);
  FusedArithmetic<true> with_outputs(atom, gas, 840.0, 1e-7, 1447.0);
  const std::string run = "run " + std::to_string(kStepsPerIteration) + " pre no post no";
  std::vector<double> ratios;
  for (auto _ : state) {
    const double a = seconds_for(bare.get(), run);
    const auto start = std::chrono::steady_clock::now();
    for (int s = 0; s < kStepsPerIteration; ++s) {
      if (store_outputs) {
        with_outputs.step();
      } else {
        bare_arithmetic.step();
      }
    }
    const double b =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ratios.push_back(b / a);
    state.SetIterationTime(a + b);
  }
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  state.counters["parcels"] = static_cast<double>(bare->atom->natoms);
  state.counters["cost_percent"] = 100.0 * ratios[ratios.size() / 2];
  state.SetLabel(store_outputs ? "models' arithmetic fused, with the output values"
                               : "models' arithmetic fused");
}

}  // namespace

BENCHMARK(BM_FixCost)
    ->ArgsProduct({{3000, 30000}, {1, 2, 5, 10, 20, 50, 100}})
    ->ArgNames({"parcels", "every"})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();
BENCHMARK(BM_EachFixCost)
    ->ArgsProduct({{3000, 30000},
                   {static_cast<int>(Fixes::drag), static_cast<int>(Fixes::pressure_gradient),
                    static_cast<int>(Fixes::heat)}})
    ->ArgNames({"parcels", "fix"})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();

BENCHMARK(BM_ArithmeticFloor)
    ->ArgsProduct({{3000, 30000}, {0, 1}})
    ->ArgNames({"parcels", "outputs"})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();

// LIGGGHTS needs MPI, hence our own main instead of benchmark_main. The paired medians need many
// iterations: 4 s per benchmark unless --benchmark_min_time says otherwise (a MinTime() on the
// benchmarks would override the flag).
int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  std::vector<char*> args(argv, argv + argc);
  const bool min_time_given = std::any_of(args.begin(), args.end(), [](const char* a) {
    return std::string(a).rfind("--benchmark_min_time", 0) == 0;
  });
  std::string default_min_time = "--benchmark_min_time=4";
  if (!min_time_given) args.push_back(default_min_time.data());
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  const bool bad_arguments = benchmark::ReportUnrecognizedArguments(count, args.data());
  if (!bad_arguments) benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  MPI_Finalize();
  return bad_arguments ? 1 : 0;
}
