// Unit tests of the plain-C++ gas–particle correlations (DESIGN.md §3 check values).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "liggghts_fixes/models/drag_models.h"
#include "liggghts_fixes/models/heat_models.h"
#include "liggghts_fixes/models/prescribed_gas_field.h"
#include "liggghts_fixes/models/tabulated_models.h"

using namespace cfddem::models;

namespace {

void expect_relative(double expected, double actual, double tol) {
  EXPECT_NEAR(actual, expected, tol * std::fabs(expected)) << "expected " << expected;
}

// The vectorised block evaluations against one parcel at a time: the same arithmetic, but with
// -march=native GCC may fuse a multiply-add in one loop and not the other (it did, at Re = 42,
// M = 1, with a coefficient of the fits changed), so equal to 4 units in the last place.
void expect_same_to_rounding(double one_by_one, double block) {
  EXPECT_NEAR(block, one_by_one,
              4.0 * std::numeric_limits<double>::epsilon() * std::fabs(one_by_one))
      << "one by one " << one_by_one;
}

// Φ(Re, M) = expected, to `tol` relative, for each {Re, M, expected}.
struct DragCheckValue {
  double Re, M, expected;
};
void expect_drag_check_values(const std::vector<DragCheckValue>& values, double tol) {
  for (const DragCheckValue& v : values) {
    SCOPED_TRACE("Re " + std::to_string(v.Re) + " M " + std::to_string(v.M));
    expect_relative(v.expected, ling_drag_factor(v.Re, v.M), tol);
  }
}

}  // namespace

TEST(LingDrag, CheckValuesOfDesignNotes) {
  expect_drag_check_values({{100.0, 0.0, 4.5574},
                            {1000.0, 0.3, 20.523},
                            {3e4, 0.74, 651.39},
                            {3e4, 1.0, 947.57},
                            {3e4, 1.2, 1089.6},
                            {3e4, 1.75, 1174.9}},
                           1e-4);
}

// The published fits are continuous only to the precision of their rounded coefficients
// (e.g. ξ(M = 0.6) = Σ f_i(0.6)·L_i is 2e-3 rather than 0): over 0.01 <= Re <= 2e5 the jumps
// are below 1.7e-3 relative, so this is the tolerance of "continuous".
TEST(LingDrag, ContinuousAtRegimeBoundaries) {
  for (double M : {0.6, 1.0, 1.75}) {
    for (double log_re = -2.0; log_re <= 5.3; log_re += 0.05) {
      const double Re = std::pow(10.0, log_re);
      const double below = ling_drag_factor(Re, M - 1e-12);
      const double above = ling_drag_factor(Re, M + 1e-12);
      EXPECT_NEAR(below, above, 2e-3 * below) << "M = " << M << ", Re = " << Re;
    }
  }
}

TEST(LingDrag, StokesLimit) {
  for (double M : {0.0, 0.3, 0.8, 1.3, 2.0}) {
    EXPECT_NEAR(ling_drag_factor(1e-8, M), 1.0, 1e-5) << "M = " << M;
    EXPECT_NEAR(ling_drag_factor(1e-3, M), 1.0, 2e-2) << "M = " << M;
  }
  EXPECT_EQ(ling_drag_factor(0.0, 0.5), 1.0);
}

TEST(LingDrag, StandardDragLimit) {
  // M = 0 is exactly the Clift–Gauvin standard curve ...
  for (double Re : {0.1, 1.0, 10.0, 100.0, 1e3, 1e4, 1e5}) {
    EXPECT_DOUBLE_EQ(ling_drag_factor(Re, 0.0), clift_gauvin_factor(Re)) << Re;
  }
  // ... which is Schiller–Naumann where the drag-crisis term is negligible (Re <= 100: < 0.2 %).
  for (double Re : {0.1, 1.0, 10.0, 100.0}) {
    expect_relative(schiller_naumann_factor(Re), clift_gauvin_factor(Re), 2e-3);
  }
  EXPECT_DOUBLE_EQ(drag_factor(DragLaw::stokes, 1e4, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(drag_factor(DragLaw::schiller_naumann, 50.0, 1.0),
                   schiller_naumann_factor(50.0));
}

// Between M = 1 and 1.75 Φ is the supersonic blend, not yet the M = 1.75 curve: at high Re the
// drag rises with M all the way to 1.75 (the bow shock strengthens) and is the M = 1.75 curve
// beyond. Check value Φ(3e4, 1.5) = 1155.34, from a separate evaluation of Parmar et al.'s fits
// (one that reproduces the check values above).
TEST(LingDrag, SupersonicBlendRisesUpToMachOnePointSevenFive) {
  expect_relative(1155.34, ling_drag_factor(3e4, 1.5), 1e-4);
  for (const double Re : {1e3, 3e4}) {
    double previous = ling_drag_factor(Re, 1.0);
    for (const double M : {1.2, 1.4, 1.5, 1.6, 1.7, 1.75}) {
      const double Phi = ling_drag_factor(Re, M);
      EXPECT_GT(Phi, previous) << "Re " << Re << " M " << M;
      previous = Phi;
    }
    for (const double M : {2.0, 3.0}) {
      EXPECT_EQ(ling_drag_factor(Re, M), ling_drag_factor(Re, 1.75)) << "Re " << Re << " M " << M;
    }
  }
}

// Check values where the blends are most sensitive to their own coefficients: at M = 0.9 the three
// ξ polynomials differ most (so the Lagrange nodes in ln Re matter), and just above M = 1 the
// exp((1 - M)/0.01..) terms of η are still 10-20 % of f (they are < 1e-7 by M = 1.2, where the
// check value above is). Re = 1e3 and 3e4 weight η's three nodes differently, so each of the
// three terms shows. Values from a separate double-precision evaluation of Parmar et al.'s
// fits (one that reproduces the check values above), to 8 significant digits: hence 1e-6, far
// below the 1e-4 to 1e-3 by which a node moved by 0.1 or a decay constant off by 10 % shifts Φ.
TEST(LingDrag, CheckValuesWhereTheBlendsBend) {
  expect_drag_check_values({{1e2, 0.9, 5.4955113},
                            {1e4, 0.9, 244.97772},
                            {1e3, 1.02, 37.612745},
                            {3e4, 1.02, 999.9769},
                            {1e2, 1.05, 6.3767597}},
                           1e-6);
}

TEST(VolumeFraction, SanganiFormAndCap) {
  EXPECT_DOUBLE_EQ(volume_fraction_factor(0.0, 0.3), 1.0);
  expect_relative((1.0 + 0.4) / std::pow(0.8, 3), volume_fraction_factor(0.2, 0.3), 1e-14);
  EXPECT_DOUBLE_EQ(volume_fraction_factor(0.5, 0.3), volume_fraction_factor(0.3, 0.3));
  EXPECT_DOUBLE_EQ(volume_fraction_factor(-0.1, 0.3), 1.0);
}

TEST(DragForce, StokesDragTimesFactors) {
  DragInput in;
  in.rho_g = 3.7;
  in.mu_g = 2.4e-5;
  in.sound_speed = 410.0;
  in.alpha_g = 0.8;
  in.diameter = 9e-4;
  in.u_rel[0] = 300.0;
  in.u_rel[1] = -40.0;
  const DragResult r = drag_force(DragLaw::ling, in, 0.3);
  const double slip = std::hypot(300.0, 40.0);
  expect_relative(3.7 * slip * 9e-4 / 2.4e-5, r.Re, 1e-14);
  expect_relative(slip / 410.0, r.M, 1e-14);
  const double coefficient =
      3.0 * M_PI * 2.4e-5 * 9e-4 * ling_drag_factor(r.Re, r.M) * volume_fraction_factor(0.2, 0.3);
  expect_relative(coefficient * 300.0, r.force[0], 1e-13);
  expect_relative(coefficient * -40.0, r.force[1], 1e-13);
  EXPECT_EQ(r.force[2], 0.0);
  EXPECT_DOUBLE_EQ(drag_force(DragLaw::ling, in, -1.0).Psi, 1.0);
}

TEST(GunnNusselt, CheckValues) {
  EXPECT_NEAR(gunn_nusselt(1.0, 0.0, 0.7), 2.0, 1e-12);
  EXPECT_NEAR(gunn_nusselt(0.8, 3e4, 0.71), 229.2, 0.05);
}

TEST(HeatRate, DefinitionAndExactRelaxation) {
  const double Q = convective_heat_rate(100.0, 0.03, 1e-3, 400.0, 300.0);
  expect_relative(M_PI * 1e-6 * (100.0 * 0.03 / 1e-3) * 100.0, Q, 1e-14);
  // T(dt) = T_g + (T - T_g) e^{-dt/τ}
  const double G = 2.0, C = 3.0, dt = 0.7;
  expect_relative(400.0 + (300.0 - 400.0) * std::exp(-dt * G / C),
                  relax_temperature(300.0, 400.0, relaxation_decay(G, C, dt)), 1e-14);
  EXPECT_DOUBLE_EQ(relax_temperature(350.0, 350.0, relaxation_decay(G, C, dt)), 350.0);
  // The series used for dt/τ < 1e-3 (the DEM case) against expm1, on both sides of the switch.
  for (const double small_dt : {1e-9, 1e-6, 1.4e-3}) {
    expect_relative(std::expm1(-small_dt * G / C), relaxation_decay(G, C, small_dt), 1e-15);
  }
}

TEST(PrescribedField, UniformStateLinearPressure) {
  cfddem::GasAtPoint s;
  s.rho = 1.2;
  s.u[0] = 10.0;
  s.p = 1e5;
  s.grad_p[0] = -2e3;
  s.grad_p[2] = 5e2;
  s.T = 300.0;
  const double x_ref[3] = {1.0, 0.0, 0.0};
  PrescribedGasField field(s, x_ref);
  const double x[6] = {1.0, 0.0, 0.0, 2.0, 3.0, 0.1};
  cfddem::GasAtPoint out[2];
  field.sample(2, x, out);
  EXPECT_DOUBLE_EQ(out[0].p, 1e5);
  EXPECT_DOUBLE_EQ(out[1].p, 1e5 - 2e3 + 50.0);
  EXPECT_DOUBLE_EQ(out[1].u[0], 10.0);
  EXPECT_DOUBLE_EQ(out[1].rho, 1.2);
  // Sutherland fits reproduce the air values of DESIGN.md at 300 K.
  EXPECT_NEAR(sutherland_viscosity_air(300.0), 1.846e-5, 0.01e-5);
  EXPECT_NEAR(sutherland_conductivity_air(300.0), 0.0263, 0.0005);
}

// The Sutherland forms of the prescribed field, written out here from their documented constants
// (prescribed_gas_field.h): mu = 1.716e-5 (T/273.15)^1.5 (273.15 + 110.4)/(T + 110.4),
// kappa = 0.0241 (T/273.15)^1.5 (273.15 + 194)/(T + 194). The 300 K check above is almost blind to
// S (S off by 10 % moves mu(300 K) by 0.2 %, inside its 0.5 % band); away from T0 it is not
// (1.9 % at 1000 K), so they are compared over 200-2000 K to round-off (1e-13 relative: one pow,
// a few multiplications).
TEST(PrescribedField, SutherlandFormsOverTheirRange) {
  for (const double T : {200.0, 273.15, 419.0, 1000.0, 2000.0}) {
    const double ratio = std::pow(T / 273.15, 1.5);
    expect_relative(1.716e-5 * ratio * (273.15 + 110.4) / (T + 110.4), sutherland_viscosity_air(T),
                    1e-13);
    expect_relative(0.0241 * ratio * (273.15 + 194.0) / (T + 194.0), sutherland_conductivity_air(T),
                    1e-13);
  }
}

// The fixes evaluate Φ and Nu from tables (tabulated_models.h); the exact models stay the
// reference. Linear interpolation on 128 nodes per octave of Re: the relative error is below
// ~2e-6 by the cell width, so 1e-5 (ten times below the 1e-4 of the check values) is the stated
// tolerance, over Re 1e-3..1e6 and M 0..3 on a grid that does not align with the table nodes.
TEST(TabulatedModels, DragFactorMatchesExactModels) {
  const TabulatedDragFactor& table = tabulated_drag_factor();
  double worst = 0.0;
  for (double log_re = -3.0; log_re <= 6.0; log_re += 0.0007) {
    const double Re = std::pow(10.0, log_re);
    for (double M = 0.0; M <= 3.0; M += 0.0123) {
      const double exact = ling_drag_factor(Re, M);
      worst = std::max(worst, std::fabs(table(DragLaw::ling, Re, M) - exact) / exact);
    }
    for (double M : {0.6, 1.0, 1.75}) {
      const double exact = ling_drag_factor(Re, M);
      worst = std::max(worst, std::fabs(table(DragLaw::ling, Re, M) - exact) / exact);
    }
    const double cg = clift_gauvin_factor(Re);
    worst = std::max(worst, std::fabs(table(DragLaw::clift_gauvin, Re, 0.4) - cg) / cg);
    EXPECT_EQ(table(DragLaw::schiller_naumann, Re, 0.4), schiller_naumann_factor(Re));
    EXPECT_EQ(table(DragLaw::stokes, Re, 0.4), 1.0);
  }
  std::printf("tabulated Φ: largest relative error %.2e\n", worst);
  EXPECT_LT(worst, 1e-5);
  // Outside the table (and at the nodes' ends) the exact model is used.
  for (double Re : {0.0, 1e-13, 1e-4, 2e6, 1e8}) {
    EXPECT_EQ(table(DragLaw::ling, Re, 0.8), ling_drag_factor(Re, 0.8)) << Re;
  }
}

// The tables end at Re = 2^20: from there on Φ and Nu are the exact models, one parcel at a time
// and in blocks, also within a cell's width above the last node (a look-up there would
// interpolate towards a node past the table's end).
TEST(TabulatedModels, ExactModelsFromTheTopOfTheTable) {
  const TabulatedDragFactor& drag = tabulated_drag_factor();
  const TabulatedGunnNusselt& nusselt = tabulated_gunn_nusselt();
  const double top = std::ldexp(1.0, 20), cbrt_Pr = std::cbrt(0.7);
  for (const double Re : {top * (1.0 + 0.3 / 128), top * (1.0 + 0.9 / 128), 1.05e6, 1.2e6}) {
    for (const double M : {0.0, 0.4, 0.8, 1.2, 2.0}) {
      const double exact = ling_drag_factor(Re, M);
      EXPECT_EQ(drag(DragLaw::ling, Re, M), exact) << "Re " << Re << " M " << M;
      double Phi = 0.0;
      drag.evaluate(DragLaw::ling, 1, &Re, &M, &Phi);
      EXPECT_EQ(Phi, exact) << "block, Re " << Re << " M " << M;
    }
    EXPECT_EQ(drag(DragLaw::clift_gauvin, Re, 0.5), clift_gauvin_factor(Re)) << "Re " << Re;
    for (const double alpha : {0.6, 1.0}) {
      const double exact = gunn_nusselt_cbrt_pr(alpha, Re, cbrt_Pr);
      EXPECT_EQ(nusselt(alpha, Re, cbrt_Pr), exact) << "Re " << Re << " alpha " << alpha;
      double Nu = 0.0;
      nusselt.evaluate(1, &alpha, &Re, &cbrt_Pr, &Nu);
      EXPECT_EQ(Nu, exact) << "block, Re " << Re << " alpha " << alpha;
    }
  }
}

TEST(TabulatedModels, BlockEvaluationMatchesOneByOne) {
  // The drag fix evaluates Φ a block at a time (a vectorised blend for M <= 1): the values of
  // one parcel at a time, to rounding, across the Mach ranges, the range ends and outside the
  // table.
  const TabulatedDragFactor& table = tabulated_drag_factor();
  std::vector<double> Re, M;
  for (double r : {0.0, 1e-4, 0.37, 3.0, 42.0, 850.0, 2.2e4, 2e6}) {
    for (double m : {0.0, 0.3, 0.6, 0.61, 0.8, 1.0, 1.01, 1.4, 1.75, 2.5}) {
      Re.push_back(r);
      M.push_back(m);
    }
  }
  const int n = static_cast<int>(Re.size());  // more than one internal chunk
  for (DragLaw law : {DragLaw::ling, DragLaw::clift_gauvin, DragLaw::schiller_naumann}) {
    std::vector<double> Phi(Re.size());
    table.evaluate(law, n, Re.data(), M.data(), Phi.data());
    for (int j = 0; j < n; ++j) {
      expect_same_to_rounding(table(law, Re[j], M[j]), Phi[j]);
    }
  }
}

TEST(TabulatedModels, GunnNusseltMatchesExactModel) {
  const TabulatedGunnNusselt& table = tabulated_gunn_nusselt();
  double worst = 0.0;
  for (double log_re = -3.0; log_re <= 6.0; log_re += 0.0007) {
    const double Re = std::pow(10.0, log_re);
    for (double alpha : {0.4, 0.7, 1.0}) {
      for (double cbrt_Pr : {std::cbrt(0.7), 1.0}) {
        const double exact = gunn_nusselt_cbrt_pr(alpha, Re, cbrt_Pr);
        worst = std::max(worst, std::fabs(table(alpha, Re, cbrt_Pr) - exact) / exact);
      }
    }
  }
  std::printf("tabulated Nu: largest relative error %.2e\n", worst);
  EXPECT_LT(worst, 1e-5);
  for (double Re : {0.0, 1e-4, 2e6}) {
    EXPECT_EQ(table(0.8, Re, 0.9), gunn_nusselt_cbrt_pr(0.8, Re, 0.9)) << Re;
  }
}

TEST(TabulatedModels, NusseltBlockEvaluationMatchesOneByOne) {
  // The heat fix evaluates Nu a block at a time (look-ups, then a vectorised correlation): the
  // values of one parcel at a time, to rounding, also at the range ends and outside the table.
  const TabulatedGunnNusselt& table = tabulated_gunn_nusselt();
  std::vector<double> alpha, Re, cbrt_Pr;
  for (double r : {0.0, 1e-4, 9.8e-4, 0.37, 3.0, 42.0, 850.0, 2.2e4, 1.05e6, 2e6}) {
    for (double a : {0.4, 0.7, 0.95, 1.0}) {
      for (double c : {std::cbrt(0.7), 1.0}) {
        Re.push_back(r);
        alpha.push_back(a);
        cbrt_Pr.push_back(c);
      }
    }
  }
  const int n = static_cast<int>(Re.size());  // more than one internal chunk
  std::vector<double> Nu(Re.size());
  table.evaluate(n, alpha.data(), Re.data(), cbrt_Pr.data(), Nu.data());
  for (int j = 0; j < n; ++j) {
    expect_same_to_rounding(table(alpha[j], Re[j], cbrt_Pr[j]), Nu[j]);
  }
}
