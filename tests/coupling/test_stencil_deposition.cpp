// Gas <-> parcel transfer weights: interpolation is exact for linear fields (values and
// gradient), weights sum to one, and deposition conserves the deposited total exactly and is the
// transpose of interpolation, also across MPI ranks and at walls (run on 1 and 2 ranks by ctest).

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <variant>
#include <vector>

#include "cfd/gas_solver.hpp"
#include "coupling/cell_stencil.hpp"
#include "coupling/cfd_gas_field.hpp"
#include "coupling/parcel_deposition.hpp"

namespace {

// The box x in [-0.1, 0.3], y in [0, y_max] m: with y_max = 0.2 and nx = 2 ny its cells are
// square, which cannot tell dx from dy; a smaller y_max flattens them.
cfd::GasSolverConfig box_config(int nx, int ny, double y_max = 0.2) {
  cfd::GasSolverConfig config;
  config.grid = cfd::Grid{nx, ny, -0.1, 0.3, 0.0, y_max};
  for (auto& bc : config.boundary) bc.type = cfd::BoundaryType::outflow;
  return config;
}

// A linear pressure field p = p0 + a x + b y (zero-gradient ghosts break linearity, so the
// test fills the ghost cells with the linear field too, as a real linear flow would have).
struct LinearField {
  double p0 = 1.0e5, a = 2.0e4, b = -3.0e4;
  double operator()(double x, double y) const { return p0 + a * x + b * y; }
};

std::vector<double> linear_field_with_ghosts(const cfd::GasSolver& solver, const LinearField& f) {
  std::vector<double> field(solver.p().size(), 0.0);
  const cfd::Grid& g = solver.grid();
  for (int j = -cfd::kGhostLayers; j < g.ny + cfd::kGhostLayers; ++j)
    for (int i = -cfd::kGhostLayers; i < solver.slab().nx_local + cfd::kGhostLayers; ++i)
      field[solver.index(i, j)] = f(g.x_centre(solver.slab().i_begin + i), g.y_centre(j));
  return field;
}

std::pair<double, double> slab_x_range(const cfd::GasSolver& solver) {
  const cfd::Grid& g = solver.grid();
  const double lo = g.x_min + solver.slab().i_begin * g.dx();
  return {lo, lo + solver.slab().nx_local * g.dx()};
}

// Triangle interpolation of the linear field f on an nx x ny grid at random points of this rank's
// slab: the weights are a partition of unity, value and gradient (either form) exact. A gas of one
// row (ny = 1, DESIGN: 1-D as ny = 1) is interpolated along x alone, between two cells, with no
// y-gradient.
void expect_triangle_interpolation_exact(int ny, const LinearField& f, unsigned seed, int points,
                                         coupling::PressureGradient grad_p, double y_max = 0.2) {
  cfd::GasSolver solver(box_config(40, ny, y_max), MPI_COMM_WORLD);
  const std::vector<double> field = linear_field_with_ghosts(solver, f);
  const coupling::StencilBuilder builder(solver, coupling::Interpolation::triangle, grad_p);
  const auto [x_lo, x_hi] = slab_x_range(solver);
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> ux(x_lo, x_hi), uy(0.0, y_max);
  coupling::CellStencil stencil;
  for (int n = 0; n < points; ++n) {
    const double x = ux(random), y = uy(random);
    ASSERT_TRUE(builder.build(x, y, stencil));
    if (ny == 1) {
      ASSERT_EQ(stencil.count, 2);
    }
    double weight_sum = 0.0;
    for (int k = 0; k < stencil.count; ++k) {
      EXPECT_GE(stencil.weight[k], -1e-15);
      weight_sum += stencil.weight[k];
    }
    EXPECT_NEAR(weight_sum, 1.0, 1e-14);
    EXPECT_NEAR(stencil.value(field.data()), f(x, y), 1e-9 * f.p0) << "x = " << x;
    double dpdx, dpdy;
    stencil.gradient(field.data(), dpdx, dpdy);
    EXPECT_NEAR(dpdx, f.a, 1e-7 * std::abs(f.a));
    if (ny == 1) {
      EXPECT_EQ(dpdy, 0.0);
    } else {
      EXPECT_NEAR(dpdy, f.b, 1e-7 * std::abs(f.b));
    }
  }
}

TEST(CellStencil, TriangleInterpolationIsExactForLinearFields) {
  for (auto grad_p : {coupling::PressureGradient::interpolant, coupling::PressureGradient::central})
    expect_triangle_interpolation_exact(20, LinearField{}, 7, 2000, grad_p);
}

// The cell form at a point of this rank's slab: one cell, the containing one, whose value it
// takes; its central differences are exact for a linear field.
void expect_cell_stencil_takes_the_containing_cell(const cfd::GasSolver& solver) {
  const LinearField f;
  const std::vector<double> field = linear_field_with_ghosts(solver, f);
  const coupling::StencilBuilder builder(solver, coupling::Interpolation::cell);
  const auto [x_lo, x_hi] = slab_x_range(solver);
  const cfd::Grid& g = solver.grid();
  coupling::CellStencil stencil;
  const double x = 0.5 * (x_lo + x_hi) + 0.3 * g.dx(), y = 0.5 * (g.y_min + g.y_max) + 0.2 * g.dy();
  ASSERT_TRUE(builder.build(x, y, stencil));
  ASSERT_EQ(stencil.count, 1);
  const int i = static_cast<int>(std::floor((x - g.x_min) / g.dx()));
  const int j = static_cast<int>(std::floor((y - g.y_min) / g.dy()));
  EXPECT_DOUBLE_EQ(stencil.value(field.data()), f(g.x_centre(i), g.y_centre(j)));
  double dpdx, dpdy;
  stencil.gradient(field.data(), dpdx, dpdy);
  EXPECT_NEAR(dpdx, f.a, 1e-7 * f.a);
  EXPECT_NEAR(dpdy, f.b, 1e-7 * std::abs(f.b));
}

// On cells four times as long as they are high (dx = 10 mm, dy = 2.5 mm) value and gradient stay
// exact in both forms: a y-difference divided by dx instead of dy would be off by a factor 4.
TEST(CellStencil, TriangleInterpolationIsExactForLinearFieldsOnFlatCells) {
  for (auto grad_p : {coupling::PressureGradient::interpolant, coupling::PressureGradient::central})
    expect_triangle_interpolation_exact(20, LinearField{}, 9, 2000, grad_p, 0.05);
}

// The cell form on flat cells (dx = 4 dy): the containing cell's value, and central differences
// exact for a linear field in both directions.
TEST(CellStencil, CellStencilIsExactForLinearFieldsOnFlatCells) {
  expect_cell_stencil_takes_the_containing_cell(
      cfd::GasSolver(box_config(40, 20, 0.05), MPI_COMM_WORLD));
}

TEST(CellStencil, OneRowInterpolationIsLinearInX) {
  LinearField f;
  f.b = 0.0;
  for (auto grad_p : {coupling::PressureGradient::interpolant, coupling::PressureGradient::central})
    expect_triangle_interpolation_exact(1, f, 3, 500, grad_p);
}

// Triangle interpolation of a linear field at the given points, both gradient forms: value and
// gradient exact.
void expect_linear_field_exact_at(const cfd::GasSolver& solver,
                                  const std::vector<std::array<double, 2>>& points) {
  const LinearField f;
  const std::vector<double> field = linear_field_with_ghosts(solver, f);
  for (auto grad_p :
       {coupling::PressureGradient::interpolant, coupling::PressureGradient::central}) {
    const coupling::StencilBuilder builder(solver, coupling::Interpolation::triangle, grad_p);
    for (const auto& [x, y] : points) {
      coupling::CellStencil stencil;
      ASSERT_TRUE(builder.build(x, y, stencil)) << "at (" << x << ", " << y << ")";
      EXPECT_NEAR(stencil.value(field.data()), f(x, y), 1e-9 * f.p0);
      double dpdx, dpdy;
      stencil.gradient(field.data(), dpdx, dpdy);
      EXPECT_NEAR(dpdx, f.a, 1e-7 * std::abs(f.a)) << "at (" << x << ", " << y << ")";
      EXPECT_NEAR(dpdy, f.b, 1e-7 * std::abs(f.b)) << "at (" << x << ", " << y << ")";
    }
  }
}

constexpr double kBeyond[] = {0.1, 0.49, 0.51, 0.75, 0.99};  // cells beyond an edge

// Up to a cell beyond the slab edge (a parcel not yet migrated), both forms stay exact for a
// linear field: the central form's outer ghost column takes the one-sided difference (it used to
// read a cell of the next row there).
TEST(CellStencil, GradientExactUpToACellBeyondTheSlab) {
  cfd::GasSolver solver(box_config(40, 20), MPI_COMM_WORLD);
  const cfd::Grid& g = solver.grid();
  const auto [x_lo, x_hi] = slab_x_range(solver);
  std::vector<std::array<double, 2>> points;
  for (double beyond : kBeyond)
    for (double x : {x_lo - beyond * g.dx(), x_hi + beyond * g.dx()})
      points.push_back({x, 0.1 + 0.3 * g.dy()});
  expect_linear_field_exact_at(solver, points);
}

// Up to a cell beyond a periodic y side (a parcel LIGGGHTS has not yet wrapped), too: the central
// form's outer ghost row takes the one-sided difference (there is no row beyond it). Further out
// the point is beyond reach.
TEST(CellStencil, GradientExactUpToACellBeyondAPeriodicYSide) {
  cfd::GasSolverConfig config = box_config(40, 20);
  for (auto& bc : config.boundary) bc.type = cfd::BoundaryType::periodic;
  cfd::GasSolver solver(config, MPI_COMM_WORLD);
  const cfd::Grid& g = solver.grid();
  const auto [x_lo, x_hi] = slab_x_range(solver);
  const double x = x_lo + 0.37 * (x_hi - x_lo);
  std::vector<std::array<double, 2>> points;
  for (double beyond : kBeyond)
    for (double y : {g.y_min - beyond * g.dy(), g.y_max + beyond * g.dy()})
      points.push_back({x, y});
  expect_linear_field_exact_at(solver, points);
  const coupling::StencilBuilder builder(solver, coupling::Interpolation::triangle);
  for (const auto& [px, py] : points) EXPECT_FALSE(builder.beyond_a_non_periodic_side(px, py));
  coupling::CellStencil stencil;
  EXPECT_FALSE(builder.build(x, g.y_max + 1.01 * g.dy(), stencil));
}

// Which points are outside the gas: beyond a wall or an outflow, not beyond a periodic side.
TEST(CellStencil, OnlyNonPeriodicSidesBoundTheGas) {
  cfd::GasSolverConfig config = box_config(40, 20);
  config.boundary[cfd::kXMin].type = config.boundary[cfd::kXMax].type = cfd::BoundaryType::periodic;
  config.boundary[cfd::kYMin].type = config.boundary[cfd::kYMax].type = cfd::BoundaryType::wall;
  cfd::GasSolver solver(config, MPI_COMM_WORLD);
  const coupling::StencilBuilder builder(solver, coupling::Interpolation::triangle);
  const cfd::Grid& g = solver.grid();
  const double dx = g.dx(), dy = g.dy(), y = 0.5 * (g.y_min + g.y_max);
  EXPECT_FALSE(builder.beyond_a_non_periodic_side(g.x_max + 0.5 * dx, y));
  EXPECT_FALSE(builder.beyond_a_non_periodic_side(g.x_min - 0.5 * dx, y));
  EXPECT_TRUE(builder.beyond_a_non_periodic_side(g.x_min, g.y_max + 0.1 * dy));
  EXPECT_TRUE(builder.beyond_a_non_periodic_side(g.x_min, g.y_min - 0.1 * dy));
  EXPECT_FALSE(builder.beyond_a_non_periodic_side(g.x_max, g.y_max));
  const auto [px, py] = builder.onto_the_domain(g.x_max + 0.5 * dx, g.y_max + 0.5 * dy);
  EXPECT_EQ(px, g.x_max + 0.5 * dx);  // left for the periodic ghosts
  EXPECT_EQ(py, g.y_max);             // onto the wall
}

// The central form is the stencil weights times each cell's central differences, whatever the
// field: on a field that is not linear it differs from the interpolant's gradient.
TEST(CellStencil, CentralGradientIsTheWeightedCellDifferences) {
  cfd::GasSolver solver(box_config(40, 20), MPI_COMM_WORLD);
  std::vector<double> field(solver.p().size());
  std::mt19937 random(5);
  std::uniform_real_distribution<double> value(0.0, 1.0);
  for (double& p : field) p = value(random);
  const coupling::StencilBuilder central(solver, coupling::Interpolation::triangle,
                                         coupling::PressureGradient::central);
  const coupling::StencilBuilder interpolant(solver, coupling::Interpolation::triangle);
  const cfd::Grid& g = solver.grid();
  const auto [x_lo, x_hi] = slab_x_range(solver);
  const double x = 0.5 * (x_lo + x_hi) + 0.3 * g.dx(), y = 0.1 + 0.2 * g.dy();
  coupling::CellStencil s, t;
  ASSERT_TRUE(central.build(x, y, s));
  ASSERT_TRUE(interpolant.build(x, y, t));
  const int row = solver.row_stride();
  double expect_x = 0.0, expect_y = 0.0;
  for (int k = 0; k < s.count; ++k) {
    const int c = s.cell[k];
    expect_x += s.weight[k] * (field[c + 1] - field[c - 1]) / (2.0 * g.dx());
    expect_y += s.weight[k] * (field[c + row] - field[c - row]) / (2.0 * g.dy());
  }
  double dpdx, dpdy, tx, ty;
  s.gradient(field.data(), dpdx, dpdy);
  t.gradient(field.data(), tx, ty);
  EXPECT_NEAR(dpdx, expect_x, 1e-12 * std::abs(expect_x));
  EXPECT_NEAR(dpdy, expect_y, 1e-12 * std::abs(expect_y));
  EXPECT_GT(std::abs(dpdx - tx) + std::abs(dpdy - ty), 1e-3 * (std::abs(tx) + std::abs(ty)));
}

TEST(CellStencil, CellInterpolationTakesTheContainingCell) {
  expect_cell_stencil_takes_the_containing_cell(cfd::GasSolver(box_config(40, 20), MPI_COMM_WORLD));
}

// A point on the domain's edge belongs to the edge cell at a wall (its ghost is the mirror image,
// with u reversed), to the wrapped cell beyond a periodic side.
TEST(CellStencil, CellInterpolationOnTheDomainEdge) {
  for (auto sides : {cfd::BoundaryType::wall, cfd::BoundaryType::periodic}) {
    cfd::GasSolverConfig config = box_config(40, 20);
    for (auto& bc : config.boundary) bc.type = sides;
    cfd::GasSolver solver(config, MPI_COMM_WORLD);
    const coupling::StencilBuilder builder(solver, coupling::Interpolation::cell);
    const cfd::Grid& g = solver.grid();
    const cfd::Slab& slab = solver.slab();
    const bool periodic = sides == cfd::BoundaryType::periodic;
    const int beyond_x = periodic ? slab.nx_local : slab.nx_local - 1;
    const int beyond_y = periodic ? g.ny : g.ny - 1;
    coupling::CellStencil stencil;
    const double y = g.y_centre(3);
    if (slab.i_begin + slab.nx_local == g.nx) {  // this rank has the x_max side
      ASSERT_TRUE(builder.build(g.x_max, y, stencil));
      EXPECT_EQ(stencil.cell[0], solver.index(beyond_x, 3)) << "x = x_max";
    }
    const double x = g.x_centre(slab.i_begin);
    ASSERT_TRUE(builder.build(x, g.y_max, stencil));
    EXPECT_EQ(stencil.cell[0], solver.index(0, beyond_y)) << "y = y_max";
  }
}

// What the parcels see (CfdGasField): rho, u, v, p, grad p and alpha_g interpolated from the
// cells with the stencil (exact for linear fields, away from the outflow ghosts, which hold the
// edge cells' values; grad p as the weighted central differences of the cells), u_z = grad_z p = 0,
// T = p/(rho R) of the interpolated rho and p (so the equation of state holds at the parcel), mu
// and kappa of that T from the air fits, and the gas model's a and c_p there. The sources built
// from these samples balance whatever they are, so only a check of the samples themselves finds v
// taken from u, or the gradient's components swapped.
TEST(CfdGasField, SamplesTheInterpolatedGasState) {
  cfd::GasSolver solver(box_config(40, 20), MPI_COMM_WORLD);
  const LinearField rho{2.0, 3.0, -4.0}, u{100.0, 200.0, -50.0}, v{-30.0, 40.0, 60.0}, p;
  const LinearField alpha{0.7, 0.5, -0.4};
  solver.set_state([&](double x, double y) {
    return cfd::GasPrimitive{rho(x, y), u(x, y), v(x, y), p(x, y)};
  });
  const std::vector<double> alpha_g = linear_field_with_ghosts(solver, alpha);
  for (auto grad_p :
       {coupling::PressureGradient::interpolant, coupling::PressureGradient::central}) {
    const coupling::CfdGasField field(solver, coupling::Interpolation::triangle, grad_p, alpha_g);
    const cfd::Grid& g = solver.grid();
    const auto [x_lo, x_hi] = slab_x_range(solver);
    std::mt19937 random(17);
    // 1.5 cells from the edges: the central differences of the cells around the point then use
    // no outflow ghost.
    std::uniform_real_distribution<double> ux(std::max(x_lo, g.x_min + 1.5 * g.dx()),
                                              std::min(x_hi, g.x_max - 1.5 * g.dx())),
        uy(g.y_min + 1.5 * g.dy(), g.y_max - 1.5 * g.dy());
    constexpr int kPoints = 200;
    std::vector<double> x(3 * kPoints);
    for (int n = 0; n < kPoints; ++n) x[3 * n] = ux(random), x[3 * n + 1] = uy(random);
    std::vector<cfddem::GasAtPoint> out(kPoints);
    field.sample(kPoints, x.data(), out.data());
    const auto& gas = std::get<cfd::CaloricallyPerfectGas>(solver.gas());
    const cfd::AirTransportTable transport;
    for (int n = 0; n < kPoints; ++n) {
      const double px = x[3 * n], py = x[3 * n + 1];
      const cfddem::GasAtPoint& s = out[n];
      EXPECT_NEAR(s.rho, rho(px, py), 1e-13 * rho.p0) << "at (" << px << ", " << py << ")";
      EXPECT_NEAR(s.u[0], u(px, py), 1e-12 * u.p0);
      EXPECT_NEAR(s.u[1], v(px, py), 1e-12 * u.p0);
      EXPECT_EQ(s.u[2], 0.0);
      EXPECT_NEAR(s.p, p(px, py), 1e-13 * p.p0);
      EXPECT_NEAR(s.grad_p[0], p.a, 1e-7 * std::abs(p.a));
      EXPECT_NEAR(s.grad_p[1], p.b, 1e-7 * std::abs(p.b));
      EXPECT_EQ(s.grad_p[2], 0.0);
      EXPECT_NEAR(s.alpha_g, alpha(px, py), 1e-13);
      const double T = s.p / (s.rho * gas.gas_constant());
      EXPECT_NEAR(s.T, T, 1e-13 * T);
      const cfd::AirTransport expected = transport(T);
      EXPECT_NEAR(s.mu, expected.viscosity, 1e-13 * expected.viscosity);
      EXPECT_NEAR(s.kappa, expected.thermal_conductivity, 1e-13 * expected.thermal_conductivity);
      EXPECT_NEAR(s.sound_speed, gas.sound_speed(T), 1e-13 * gas.sound_speed(T));
      EXPECT_NEAR(s.cp, gas.cp(T), 1e-13 * gas.cp(T));
    }
  }
}

// The share phi grad p taken out of the gas with dem.pressure_gradient_reaction = deposited is,
// in each cell, the faces' phi_f = 1 - (alpha_L + alpha_R)/2 times half the pressure difference
// across them, over h: on rough p and alpha_g fields that is not what phi of the cell alone would
// give (a mutant with phi_c kept every run's totals), and summed over a periodic box it is the
// sum over the faces of phi_f (p_R - p_L) / h.
TEST(PhiGradP, FaceByFaceAsTheAlphaTermHasIt) {
  cfd::GasSolverConfig config = box_config(16, 8);
  for (auto& bc : config.boundary) bc.type = cfd::BoundaryType::periodic;
  cfd::GasSolver solver(config, MPI_COMM_WORLD);
  // Rough but smooth-free fields: a different value in every cell.
  auto rough = [](double x, double y) { return std::sin(1e3 * x + 37.0 * std::cos(2e3 * y)); };
  solver.set_alpha_g([&](double x, double y) { return 0.7 + 0.2 * rough(y, x); });
  solver.set_state([&](double x, double y) {
    return cfd::GasPrimitive{1.2, 0.0, 0.0, 1.0e5 * (1.0 + 0.1 * rough(x, y))};
  });
  std::vector<double> mx(solver.p().size(), 0.0), my(solver.p().size(), 0.0);
  coupling::subtract_phi_grad_p(solver, mx, my);
  const std::vector<double>& p = solver.p();
  const std::vector<double>& alpha = solver.alpha_g();
  const cfd::Grid& g = solver.grid();
  auto phi_face = [&](int a, int b) { return 1.0 - 0.5 * (alpha[a] + alpha[b]); };
  double sum_x = 0.0, faces_x = 0.0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < solver.slab().nx_local; ++i) {
      const int c = solver.index(i, j), e = solver.index(i + 1, j), w = solver.index(i - 1, j),
                n = solver.index(i, j + 1), s = solver.index(i, j - 1);
      const double expect_x =
          -(phi_face(c, e) * (p[e] - p[c]) + phi_face(w, c) * (p[c] - p[w])) / (2.0 * g.dx());
      const double expect_y =
          -(phi_face(c, n) * (p[n] - p[c]) + phi_face(s, c) * (p[c] - p[s])) / (2.0 * g.dy());
      EXPECT_NEAR(mx[c], expect_x, 1e-9 * std::abs(1e5 / g.dx()));
      EXPECT_NEAR(my[c], expect_y, 1e-9 * std::abs(1e5 / g.dy()));
      // What phi of the cell alone would give differs on these fields.
      const double cell_alone = -(1.0 - alpha[c]) * (p[e] - p[w]) / (2.0 * g.dx());
      if (i == 3 && j == 3) {
        EXPECT_GT(std::abs(mx[c] - cell_alone), 1e-3 * std::abs(cell_alone));
      }
      sum_x += mx[c];
      faces_x -= phi_face(c, e) * (p[e] - p[c]) / g.dx();
    }
  MPI_Allreduce(MPI_IN_PLACE, &sum_x, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, &faces_x, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_NEAR(sum_x, faces_x, 1e-9 * std::abs(faces_x));
}

// With a uniform alpha_g the faces' phi_f are all 1 - alpha_g, so on a linear pressure the share
// is (1 - alpha_g) grad p exactly, in both components, whatever the cells' aspect ratio (here
// dx = 4 dy): the interior cells' central differences of a linear field are its gradient.
TEST(PhiGradP, IsPhiTimesTheGradientOfALinearPressureOnFlatCells) {
  cfd::GasSolverConfig config = box_config(16, 16, 0.1);
  cfd::GasSolver solver(config, MPI_COMM_WORLD);
  constexpr double kAlpha = 0.7;
  const LinearField p;
  solver.set_alpha_g([](double, double) { return kAlpha; });
  solver.set_state([&](double x, double y) { return cfd::GasPrimitive{1.2, 0.0, 0.0, p(x, y)}; });
  std::vector<double> mx(solver.p().size(), 0.0), my(solver.p().size(), 0.0);
  coupling::subtract_phi_grad_p(solver, mx, my);
  const cfd::Grid& g = solver.grid();
  ASSERT_DOUBLE_EQ(g.dx(), 4.0 * g.dy());
  int checked = 0;
  for (int j = 1; j < g.ny - 1; ++j)  // away from the outflow ghosts (zero gradient)
    for (int i = 0; i < solver.slab().nx_local; ++i) {
      const int i_global = solver.slab().i_begin + i;
      if (i_global == 0 || i_global == g.nx - 1) continue;
      const int c = solver.index(i, j);
      EXPECT_NEAR(mx[c], -(1.0 - kAlpha) * p.a, 1e-9 * std::abs(p.a)) << "cell " << i_global;
      EXPECT_NEAR(my[c], -(1.0 - kAlpha) * p.b, 1e-9 * std::abs(p.b)) << "row " << j;
      ++checked;
    }
  EXPECT_GT(checked, 0);
}

// Deposits random parcels (some next to walls and slab edges) and checks that the folded cell
// totals over all ranks equal the parcel totals to round-off.
void check_deposition_conserves(coupling::Interpolation method, cfd::BoundaryType walls) {
  cfd::GasSolverConfig config = box_config(30, 10);
  for (auto& bc : config.boundary) bc.type = walls;
  cfd::GasSolver solver(config, MPI_COMM_WORLD);
  const coupling::StencilBuilder builder(solver, method);
  coupling::CellDeposits deposits(solver.p().size());
  const auto [x_lo, x_hi] = slab_x_range(solver);
  std::mt19937 random(11 + solver.rank());
  std::uniform_real_distribution<double> ux(x_lo, x_hi), uy(0.0, 0.2), value(-1.0, 2.0);
  double parcel_totals[4] = {0, 0, 0, 0};
  coupling::CellStencil stencil;
  for (int n = 0; n < 500; ++n) {
    const double x = n % 10 == 0 ? x_lo + 1e-9 : ux(random);  // on the slab edge
    const double y = n % 7 == 0 ? 0.2 - 1e-9 : uy(random);    // at the top wall
    const double v[4] = {value(random), value(random), value(random), value(random)};
    ASSERT_TRUE(builder.build(x, y, stencil));
    deposits.add(stencil, v[0], v[1], v[2], v[3]);
    for (int k = 0; k < 4; ++k) parcel_totals[k] += v[k];
  }
  deposits.fold(solver);
  double cell_totals[4] = {0, 0, 0, 0};
  const std::vector<double>* fields[4] = {&deposits.particle_volume, &deposits.force_x,
                                          &deposits.force_y, &deposits.power};
  for (int j = -cfd::kGhostLayers; j < solver.grid().ny + cfd::kGhostLayers; ++j)
    for (int i = -cfd::kGhostLayers; i < solver.slab().nx_local + cfd::kGhostLayers; ++i) {
      const bool owned = i >= 0 && i < solver.slab().nx_local && j >= 0 && j < solver.grid().ny;
      for (int k = 0; k < 4; ++k) {
        const double value_here = (*fields[k])[solver.index(i, j)];
        if (owned)
          cell_totals[k] += value_here;
        else
          EXPECT_EQ(value_here, 0.0) << "ghost cell not folded";
      }
    }
  MPI_Allreduce(MPI_IN_PLACE, cell_totals, 4, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, parcel_totals, 4, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(cell_totals[k], parcel_totals[k], 1e-12 * 500);
}

TEST(ParcelDeposition, TriangleWeightsConserveTotalsAtWalls) {
  check_deposition_conserves(coupling::Interpolation::triangle, cfd::BoundaryType::wall);
}
TEST(ParcelDeposition, CellWeightsConserveTotals) {
  check_deposition_conserves(coupling::Interpolation::cell, cfd::BoundaryType::wall);
}
TEST(ParcelDeposition, TriangleWeightsConserveTotalsPeriodic) {
  check_deposition_conserves(coupling::Interpolation::triangle, cfd::BoundaryType::periodic);
}

// Deposition is the transpose of interpolation: for any cell field f whose ghosts are filled by
// the boundaries (GasSolver::fill_ghosts, the rule of alpha_g), what the parcels deposit, folded,
// summed against f over the owned cells equals the sum of each parcel's value times f
// interpolated at it. The totals above cannot see a ghost share folded onto the wrong cell (a
// wall ghost onto the far row, a periodic wrap off by one, a slab's columns reversed); this can.
void check_deposition_is_adjoint(coupling::Interpolation method, cfd::BoundaryType sides) {
  cfd::GasSolverConfig config = box_config(30, 10);
  for (auto& bc : config.boundary) bc.type = sides;
  cfd::GasSolver solver(config, MPI_COMM_WORLD);
  const coupling::StencilBuilder builder(solver, method);
  std::mt19937 random(5 + solver.rank());
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> f(solver.p().size(), 0.0);
  for (int j = 0; j < solver.grid().ny; ++j)
    for (int i = 0; i < solver.slab().nx_local; ++i) f[solver.index(i, j)] = unit(random);
  solver.fill_ghosts(f);
  coupling::CellDeposits deposits(solver.p().size());
  const auto [x_lo, x_hi] = slab_x_range(solver);
  const cfd::Grid& g = solver.grid();
  double sums[2] = {0.0, 0.0};  // parcels: sum q f(x_p); cells: sum D_c f_c
  coupling::CellStencil stencil;
  // Beyond a periodic side parcels not yet wrapped by LIGGGHTS: up to 0.9 of a cell.
  const double beyond = sides == cfd::BoundaryType::periodic ? 0.9 : 0.0;
  for (int n = 0; n < 500; ++n) {
    // Every fifth parcel within half a cell of a side, where the stencils reach the ghosts.
    const bool edge = n % 5 == 0;
    const double x = edge && n % 2 == 0
                         ? (n % 4 == 0 ? x_lo - beyond * g.dx() * unit(random)
                                       : x_hi - 1e-12 + beyond * g.dx() * unit(random))
                         : x_lo + (x_hi - x_lo) * unit(random);
    const double y_low = ((0.5 + beyond) * unit(random) - beyond) * g.dy();
    const double y = edge && n % 2 == 1 ? (n % 3 == 0 ? y_low : 0.2 - y_low) : 0.2 * unit(random);
    const double q = unit(random) - 0.3;
    ASSERT_TRUE(builder.build(x, y, stencil));
    deposits.add(stencil, q, 0.0, 0.0, 0.0);
    sums[0] += q * stencil.value(f.data());
  }
  deposits.fold(solver);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < solver.slab().nx_local; ++i)
      sums[1] += deposits.particle_volume[solver.index(i, j)] * f[solver.index(i, j)];
  MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_NEAR(sums[1], sums[0], 1e-12 * 500) << "deposition is not the transpose of interpolation";
}

TEST(ParcelDeposition, TriangleDepositionIsTheTransposeOfInterpolationAtWalls) {
  check_deposition_is_adjoint(coupling::Interpolation::triangle, cfd::BoundaryType::wall);
}
TEST(ParcelDeposition, TriangleDepositionIsTheTransposeOfInterpolationPeriodic) {
  check_deposition_is_adjoint(coupling::Interpolation::triangle, cfd::BoundaryType::periodic);
}
TEST(ParcelDeposition, TriangleDepositionIsTheTransposeOfInterpolationAtOutflows) {
  check_deposition_is_adjoint(coupling::Interpolation::triangle, cfd::BoundaryType::outflow);
}
TEST(ParcelDeposition, CellDepositionIsTheTransposeOfInterpolation) {
  check_deposition_is_adjoint(coupling::Interpolation::cell, cfd::BoundaryType::wall);
}

}  // namespace
