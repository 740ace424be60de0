// The face reconstruction (cfd/reconstruction.hpp) on its own:
//  - MUSCL-minmod is the kappa = 1/3 scheme: away from extrema its face value is
//    q_i + (1 - kappa)/4 dq_minus + (1 + kappa)/4 dq_plus = -q_{i-1}/6 + 5 q_i/6 + q_{i+1}/3,
//    which is exact for the cell averages of a parabola and third-order accurate for those of
//    any smooth function (van Leer 1977; Anderson, Thomas & van Leer 1986);
//  - MUSCL-van Leer is exact for linear data and second-order accurate;
//  - both limiters return q_i at an extremum and keep every face value between the two cells
//    next to the face.
// Face values are built by cfd::reconstruct_line, as in the solver, from exact cell averages.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <utility>
#include <vector>

#include "cfd/reconstruction.hpp"

namespace {

using cfd::MusclMinmod;
using cfd::MusclVanLeer;

/// Face values of a line of cells: face f lies between cells f and f + 1, f = 0..n - 1.
struct FaceValues {
  std::vector<double> left, right;
};

/// Reconstructs the n - 3 interior faces of n cell values (each face needs two cells per side).
template <class Reconstructor>
FaceValues reconstruct(const Reconstructor& scheme, const std::vector<double>& cells) {
  const int faces = static_cast<int>(cells.size()) - 3;
  FaceValues values{std::vector<double>(faces), std::vector<double>(faces)};
  // Face f of the call lies between cells[f + 1] and cells[f + 2].
  cfd::reconstruct_line(scheme, cells.data() + 1, 1, faces, values.left.data(),
                        values.right.data());
  return values;
}

/// Cell averages over [x0 + i h, x0 + (i + 1) h] of the function whose antiderivative is given.
std::vector<double> cell_averages(const std::function<double(double)>& antiderivative, double x0,
                                  double h, int n) {
  std::vector<double> averages(n);
  for (int i = 0; i < n; ++i)
    averages[i] = (antiderivative(x0 + (i + 1) * h) - antiderivative(x0 + i * h)) / h;
  return averages;
}

/// Largest |face value - q(x_face)| over the faces of exp(x) on [0, 1] with n cells; exp has
/// no extremum, and dq_minus / dq_plus = exp(-h) is well inside the limiters' smooth range.
template <class Reconstructor>
double max_face_error_on_exponential(const Reconstructor& scheme, int n) {
  const double h = 1.0 / n;
  const FaceValues faces =
      reconstruct(scheme, cell_averages([](double x) { return std::exp(x); }, 0.0, h, n));
  double error = 0.0;
  for (int f = 0; f < static_cast<int>(faces.left.size()); ++f) {
    const double exact = std::exp((f + 2) * h);
    error = std::max({error, std::abs(faces.left[f] - exact), std::abs(faces.right[f] - exact)});
  }
  return error;
}

TEST(Reconstruction, MinmodIsTheKappaOneThirdFormulaOnMonotoneData) {
  // Cell averages of x^2 on x > 0 (ratio of neighbouring differences between 1/3 and 1).
  const double h = 0.1;
  const std::vector<double> cells =
      cell_averages([](double x) { return x * x * x / 3.0; }, 0.0, h, 12);
  const FaceValues faces = reconstruct(MusclMinmod(), cells);
  for (int f = 0; f < static_cast<int>(faces.left.size()); ++f) {
    SCOPED_TRACE(f);
    const double* q = cells.data() + f + 1;  // q[0], q[1] are the cells left and right of face f
    const double x_face = (f + 2) * h;
    // Round-off of sums of O(1) values.
    constexpr double kTolerance = 1e-14;
    EXPECT_NEAR(faces.left[f], -q[-1] / 6.0 + 5.0 * q[0] / 6.0 + q[1] / 3.0, kTolerance);
    EXPECT_NEAR(faces.right[f], -q[2] / 6.0 + 5.0 * q[1] / 6.0 + q[0] / 3.0, kTolerance);
    // The kappa = 1/3 face value of a parabola's cell averages is its exact point value.
    EXPECT_NEAR(faces.left[f], x_face * x_face, kTolerance);
    EXPECT_NEAR(faces.right[f], x_face * x_face, kTolerance);
  }
}

TEST(Reconstruction, VanLeerIsExactForLinearData) {
  const std::vector<double> cells = {0.3, 0.5, 0.7, 0.9, 1.1, 1.3, 1.5};
  const FaceValues faces = reconstruct(MusclVanLeer(), cells);
  for (int f = 0; f < static_cast<int>(faces.left.size()); ++f) {
    const double exact = 0.5 * (cells[f + 1] + cells[f + 2]);
    // Round-off of sums of O(1) values.
    EXPECT_NEAR(faces.left[f], exact, 1e-15) << "face " << f;
    EXPECT_NEAR(faces.right[f], exact, 1e-15) << "face " << f;
  }
}

TEST(Reconstruction, VanLeerIsItsHarmonicLimiterOnMonotoneData) {
  // Cell averages of exp(3 x): neighbouring differences in the ratio exp(-0.3).
  const double h = 0.1;
  const std::vector<double> cells =
      cell_averages([](double x) { return std::exp(3.0 * x) / 3.0; }, 0.0, h, 12);
  // van Leer (1974): q_{i+1/2} = q_i + phi(r) dq_plus / 2, phi(r) = (r + |r|) / (1 + |r|),
  // r = dq_minus / dq_plus.
  auto van_leer_face = [](double q_upwind, double q_cell, double q_downwind) {
    const double r = (q_cell - q_upwind) / (q_downwind - q_cell);
    return q_cell + 0.5 * (r + std::abs(r)) / (1.0 + std::abs(r)) * (q_downwind - q_cell);
  };
  const FaceValues faces = reconstruct(MusclVanLeer(), cells);
  for (int f = 0; f < static_cast<int>(faces.left.size()); ++f) {
    const double* q = cells.data() + f + 1;  // q[0], q[1] are the cells left and right of face f
    // Round-off of a few operations on values up to exp(3.6) ~ 37.
    constexpr double kTolerance = 1e-13;
    EXPECT_NEAR(faces.left[f], van_leer_face(q[-1], q[0], q[1]), kTolerance) << "face " << f;
    EXPECT_NEAR(faces.right[f], van_leer_face(q[2], q[1], q[0]), kTolerance) << "face " << f;
  }
}

TEST(Reconstruction, FaceValuesConvergeAtTheFormalOrder) {
  std::printf("%6s %14s %7s %14s %7s\n", "cells", "minmod error", "order", "van Leer error",
              "order");
  double previous_minmod = 0.0, previous_van_leer = 0.0;
  for (int n : {20, 40, 80}) {
    const double minmod = max_face_error_on_exponential(MusclMinmod(), n);
    const double van_leer = max_face_error_on_exponential(MusclVanLeer(), n);
    if (n == 20) {
      std::printf("%6d %14.4e %7s %14.4e %7s\n", n, minmod, "", van_leer, "");
    } else {
      const double minmod_order = std::log2(previous_minmod / minmod);
      const double van_leer_order = std::log2(previous_van_leer / van_leer);
      std::printf("%6d %14.4e %7.3f %14.4e %7.3f\n", n, minmod, minmod_order, van_leer,
                  van_leer_order);
      // Formal orders 3 and 2, both reached to within 0.1 on these grids.
      EXPECT_GT(minmod_order, 2.9);
      EXPECT_LT(minmod_order, 3.1);
      EXPECT_GT(van_leer_order, 1.9);
      EXPECT_LT(van_leer_order, 2.1);
    }
    previous_minmod = minmod, previous_van_leer = van_leer;
  }
}

template <class Reconstructor>
void expect_first_order_at_extrema(const Reconstructor& scheme) {
  // A maximum, a minimum, and flat sides: every face value is its cell's value, exactly.
  for (const auto& [minus, plus] :
       {std::pair{1.0, -2.0}, std::pair{-0.5, 3.0}, std::pair{0.0, 1.0}, std::pair{2.0, 0.0}}) {
    EXPECT_EQ(scheme.increment(minus, plus), 0.0) << minus << ", " << plus;
    EXPECT_EQ(scheme.increment(plus, minus), 0.0) << plus << ", " << minus;
  }
}

TEST(Reconstruction, LimitersVanishAtExtrema) {
  expect_first_order_at_extrema(MusclMinmod());
  expect_first_order_at_extrema(MusclVanLeer());
}

template <class Reconstructor>
void expect_bounded_by_neighbours(const Reconstructor& scheme) {
  std::mt19937 engine(2024u);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::vector<double> cells(2003);
  for (double& q : cells) q = value(engine);
  const FaceValues faces = reconstruct(scheme, cells);
  for (int f = 0; f < static_cast<int>(faces.left.size()); ++f) {
    const double low = std::min(cells[f + 1], cells[f + 2]);
    const double high = std::max(cells[f + 1], cells[f + 2]);
    // Round-off of one increment of O(1) values.
    constexpr double kSlack = 1e-15;
    EXPECT_GE(faces.left[f], low - kSlack) << "face " << f;
    EXPECT_LE(faces.left[f], high + kSlack) << "face " << f;
    EXPECT_GE(faces.right[f], low - kSlack) << "face " << f;
    EXPECT_LE(faces.right[f], high + kSlack) << "face " << f;
  }
}

TEST(Reconstruction, FaceValuesLieBetweenTheCellsNextToTheFace) {
  expect_bounded_by_neighbours(MusclMinmod());
  expect_bounded_by_neighbours(MusclVanLeer());
}

}  // namespace
