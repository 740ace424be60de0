// Physics tests of the numerical fluxes in cfd/flux/: consistency, exact rest / contact
// preservation, invariance under rotation and mirroring, supersonic upwinding, and hand-evaluated
// SLAU2 values that pin the formula of DESIGN.md section 3.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "cfd/flux/face_state.hpp"
#include "cfd/flux/hllc.hpp"
#include "cfd/flux/rusanov.hpp"
#include "cfd/flux/slau2.hpp"

namespace {

using cfd::FaceState;
using cfd::Flux;

constexpr double kPi = 3.14159265358979323846;

using FluxFunction = Flux (*)(const FaceState&, const FaceState&, double, double);

struct NamedFlux {
  const char* name;
  FluxFunction evaluate;
};

const NamedFlux kAllFluxes[] = {
    {"SLAU2", cfd::slau2_flux}, {"HLLC", cfd::hllc_flux}, {"Rusanov", cfd::rusanov_flux}};
// The two fluxes that resolve contacts exactly.
const NamedFlux kContactFluxes[] = {{"SLAU2", cfd::slau2_flux}, {"HLLC", cfd::hllc_flux}};

// Calorically perfect gas state: c = sqrt(g p / rho), H = g/(g-1) p/rho + |V|^2/2.
FaceState perfect_gas_state(double rho, double u, double v, double p, double gamma = 1.4) {
  return {rho,
          u,
          v,
          p,
          std::sqrt(gamma * p / rho),
          gamma / (gamma - 1.0) * p / rho + 0.5 * (u * u + v * v)};
}

// The Euler flux written out independently of cfd/flux/face_state_ops.hpp.
Flux exact_euler_flux(const FaceState& s, double nx, double ny) {
  const double vn = s.u * nx + s.v * ny;
  return {s.rho * vn, s.rho * s.u * vn + s.p * nx, s.rho * s.v * vn + s.p * ny, s.rho * s.H * vn};
}

// Round-off scale of each flux component for a pair of states: rho a, rho a^2 + p, rho H a with
// a = |V| + c the largest signal speed.
Flux flux_scale(const FaceState& L, const FaceState& R) {
  Flux scale{0.0, 0.0, 0.0, 0.0};
  for (const FaceState& s : {L, R}) {
    const double a = std::hypot(s.u, s.v) + s.c;
    scale.mass = std::max(scale.mass, s.rho * a);
    scale.mom_x = std::max(scale.mom_x, s.rho * a * a + s.p);
    scale.energy = std::max(scale.energy, s.rho * s.H * a);
  }
  scale.mom_y = scale.mom_x;
  return scale;
}

void expect_flux_near(const Flux& actual, const Flux& expected, const Flux& scale, double rel_tol) {
  EXPECT_NEAR(actual.mass, expected.mass, rel_tol * scale.mass);
  EXPECT_NEAR(actual.mom_x, expected.mom_x, rel_tol * scale.mom_x);
  EXPECT_NEAR(actual.mom_y, expected.mom_y, rel_tol * scale.mom_y);
  EXPECT_NEAR(actual.energy, expected.energy, rel_tol * scale.energy);
}

// A flux evaluated by hand from O(1) states: every component to 1e-15 (a few units in the last
// place).
void expect_hand_flux(const Flux& actual, const Flux& by_hand) {
  expect_flux_near(actual, by_hand, Flux{1.0, 1.0, 1.0, 1.0}, 1e-15);
}

struct Normal {
  double nx, ny;
};

std::vector<Normal> test_normals() {
  std::vector<Normal> normals = {{1.0, 0.0}, {0.0, 1.0}, {-1.0, 0.0}, {0.0, -1.0}};
  for (double angle : {0.3, 2.1, -1.2, 4.0, 0.7853981633974483}) {
    normals.push_back({std::cos(angle), std::sin(angle)});
  }
  return normals;
}

struct StatePair {
  const char* name;
  FaceState L, R;
};

// Pairs spanning the regimes: low Mach, subsonic, transonic, supersonic, expansion, compression,
// strong pressure ratio, tangential shear.
std::vector<StatePair> test_state_pairs() {
  return {
      {"low Mach", perfect_gas_state(1.2, 0.3, -0.2, 101325.0),
       perfect_gas_state(1.1, 0.25, 0.1, 101300.0)},
      {"subsonic", perfect_gas_state(1.0, 0.4, 0.1, 1.0), perfect_gas_state(0.8, 0.2, -0.3, 0.7)},
      {"transonic", perfect_gas_state(1.0, 1.1, 0.0, 1.0), perfect_gas_state(0.5, 0.6, 0.2, 0.4)},
      {"supersonic", perfect_gas_state(1.0, 3.0, 0.5, 1.0), perfect_gas_state(1.5, 2.8, -0.4, 1.3)},
      {"expansion", perfect_gas_state(1.0, -1.5, 0.2, 1.0), perfect_gas_state(0.9, 1.2, 0.3, 0.8)},
      {"compression", perfect_gas_state(1.0, 2.0, 0.0, 1.0),
       perfect_gas_state(1.3, -2.0, 0.1, 1.2)},
      {"strong pressure ratio", perfect_gas_state(1.0, 0.0, 0.0, 1000.0),
       perfect_gas_state(1.0, 0.0, 0.0, 0.01)},
      {"shear", perfect_gas_state(1.0, 0.0, 2.0, 1.0), perfect_gas_state(0.5, 0.0, -1.0, 1.0)},
  };
}

// --- consistency: F(U, U, n) is the Euler flux --------------------------------------------------

TEST(Flux, ConsistentWithEulerFlux) {
  for (const NamedFlux& flux : kAllFluxes) {
    SCOPED_TRACE(flux.name);
    for (const StatePair& pair : test_state_pairs()) {
      SCOPED_TRACE(pair.name);
      for (const FaceState& s : {pair.L, pair.R}) {
        for (const Normal& n : test_normals()) {
          expect_flux_near(flux.evaluate(s, s, n.nx, n.ny), exact_euler_flux(s, n.nx, n.ny),
                           flux_scale(s, s), 1e-14);
        }
      }
    }
  }
}

// --- rest: equal p, zero velocity -> mass and energy flux exactly 0, momentum exactly p n ------

void expect_exact_rest_flux(const Flux& F, double p, const Normal& n) {
  EXPECT_EQ(F.mass, 0.0);
  EXPECT_EQ(F.energy, 0.0);
  EXPECT_EQ(F.mom_x, p * n.nx);
  EXPECT_EQ(F.mom_y, p * n.ny);
}

TEST(Flux, RestStateAcrossDensityJumpIsExact) {
  // Uniform p, different temperatures (so different rho, c, H on each side); random normals.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> log_rho(-2.0, 2.0), log_p(0.0, 7.0), angle(-4.0, 4.0);
  for (int trial = 0; trial < 5000; ++trial) {
    const double p = std::pow(10.0, log_p(rng));
    const FaceState L = perfect_gas_state(std::pow(10.0, log_rho(rng)), 0.0, 0.0, p);
    const FaceState R = perfect_gas_state(std::pow(10.0, log_rho(rng)), 0.0, 0.0, p);
    const double theta = trial < 4 ? 0.5 * kPi * trial : angle(rng);
    const Normal n{std::cos(theta), std::sin(theta)};
    for (const NamedFlux& flux : kContactFluxes) {
      SCOPED_TRACE(flux.name);
      expect_exact_rest_flux(flux.evaluate(L, R, n.nx, n.ny), p, n);
    }
  }
}

TEST(Flux, RestStateWithoutJumpIsExactForAllFluxes) {
  // Rusanov is exact at rest only when both sides are the same state: its dissipation acts on
  // the density jump (see RusanovSmearsStationaryContact).
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> log_rho(-2.0, 2.0), log_p(0.0, 7.0), angle(-4.0, 4.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const FaceState s =
        perfect_gas_state(std::pow(10.0, log_rho(rng)), 0.0, 0.0, std::pow(10.0, log_p(rng)));
    const double theta = angle(rng);
    const Normal n{std::cos(theta), std::sin(theta)};
    for (const NamedFlux& flux : kAllFluxes) {
      SCOPED_TRACE(flux.name);
      expect_exact_rest_flux(flux.evaluate(s, s, n.nx, n.ny), s.p, n);
    }
  }
}

// --- contacts -------------------------------------------------------------------------------

TEST(Flux, StationaryShearContactCarriesNoMass) {
  // Equal p, zero normal velocity, different rho and tangential velocity (slip line along the
  // face): nothing crosses the face, only the pressure acts.
  const FaceState L = perfect_gas_state(1.0, 0.0, 3.0, 2.0);
  const FaceState R = perfect_gas_state(0.2, 0.0, -2.0, 2.0);
  for (const NamedFlux& flux : kContactFluxes) {
    SCOPED_TRACE(flux.name);
    const Flux F = flux.evaluate(L, R, 1.0, 0.0);
    EXPECT_EQ(F.mass, 0.0);
    EXPECT_EQ(F.mom_x, 2.0);
    EXPECT_EQ(F.mom_y, 0.0);
    EXPECT_EQ(F.energy, 0.0);
  }
}

TEST(Flux, MovingContactIsUpwinded) {
  // A contact convected at uniform subsonic normal speed: the exact flux is the upwind Euler
  // flux, which SLAU2 and HLLC reproduce (no smearing of the density jump).
  const double theta = 0.4;
  const Normal n{std::cos(theta), std::sin(theta)};
  for (double vn : {0.3, -0.3}) {
    SCOPED_TRACE(vn);
    const FaceState L = perfect_gas_state(4.0, vn * n.nx, vn * n.ny, 1.0);
    const FaceState R = perfect_gas_state(1.0, vn * n.nx, vn * n.ny, 1.0);
    const FaceState& upwind = vn > 0.0 ? L : R;
    for (const NamedFlux& flux : kContactFluxes) {
      SCOPED_TRACE(flux.name);
      expect_flux_near(flux.evaluate(L, R, n.nx, n.ny), exact_euler_flux(upwind, n.nx, n.ny),
                       flux_scale(L, R), 1e-14);
    }
  }
}

TEST(Flux, RusanovSmearsStationaryContact) {
  // Rusanov's scalar dissipation acts on the density jump: mass flows from the dense side.
  const FaceState L = perfect_gas_state(1.0, 0.0, 0.0, 1.0);
  const FaceState R = perfect_gas_state(0.125, 0.0, 0.0, 1.0);
  const Flux F = cfd::rusanov_flux(L, R, 1.0, 0.0);
  const double s_max = std::max(L.c, R.c);
  EXPECT_GT(F.mass, 0.0);
  EXPECT_NEAR(F.mass, -0.5 * s_max * (R.rho - L.rho), 1e-15);
}

// --- symmetries -----------------------------------------------------------------------------

FaceState rotated(const FaceState& s, double angle) {
  const double c = std::cos(angle), sn = std::sin(angle);
  return {s.rho, c * s.u - sn * s.v, sn * s.u + c * s.v, s.p, s.c, s.H};
}

TEST(Flux, RotationallyInvariant) {
  for (const NamedFlux& flux : kAllFluxes) {
    SCOPED_TRACE(flux.name);
    for (const StatePair& pair : test_state_pairs()) {
      SCOPED_TRACE(pair.name);
      for (const Normal& n : test_normals()) {
        for (double phi : {0.5, 1.9, -2.7}) {
          const Flux F = flux.evaluate(pair.L, pair.R, n.nx, n.ny);
          const double c = std::cos(phi), s = std::sin(phi);
          const Flux F_rot = flux.evaluate(rotated(pair.L, phi), rotated(pair.R, phi),
                                           c * n.nx - s * n.ny, s * n.nx + c * n.ny);
          const Flux expected{F.mass, c * F.mom_x - s * F.mom_y, s * F.mom_x + c * F.mom_y,
                              F.energy};
          expect_flux_near(F_rot, expected, flux_scale(pair.L, pair.R), 1e-13);
        }
      }
    }
  }
}

TEST(Flux, MirrorSymmetric) {
  // Swapping the sides and flipping the normal describes the same face: the flux reverses.
  for (const NamedFlux& flux : kAllFluxes) {
    SCOPED_TRACE(flux.name);
    for (const StatePair& pair : test_state_pairs()) {
      SCOPED_TRACE(pair.name);
      for (const Normal& n : test_normals()) {
        const Flux F = flux.evaluate(pair.L, pair.R, n.nx, n.ny);
        const Flux F_mirror = flux.evaluate(pair.R, pair.L, -n.nx, -n.ny);
        expect_flux_near(F_mirror, {-F.mass, -F.mom_x, -F.mom_y, -F.energy},
                         flux_scale(pair.L, pair.R), 1e-14);
      }
    }
  }
}

// --- supersonic faces -----------------------------------------------------------------------

// Supersonic pair moving along n (Vn > max(c_L, c_R) on both sides, different rho, p, T and
// tangential velocities); with flip = true the mirror image, moving against n.
StatePair supersonic_pair(const Normal& n, double vn_L, double vn_R, bool flip) {
  const double sign = flip ? -1.0 : 1.0;
  const double tx = -n.ny, ty = n.nx;  // tangent
  const FaceState a =
      perfect_gas_state(1.0, sign * vn_L * n.nx + 0.4 * tx, sign * vn_L * n.ny + 0.4 * ty, 1.0);
  const FaceState b =
      perfect_gas_state(2.5, sign * vn_R * n.nx - 0.7 * tx, sign * vn_R * n.ny - 0.7 * ty, 3.0);
  return flip ? StatePair{"against n", b, a} : StatePair{"along n", a, b};
}

TEST(Flux, HllcIsUpwindAtSupersonicFaces) {
  for (const Normal& n : test_normals()) {
    for (bool flip : {false, true}) {
      const StatePair pair = supersonic_pair(n, 3.0, 2.5, flip);
      ASSERT_GT(std::min(2.5, 3.0), std::max(pair.L.c, pair.R.c));
      const FaceState& upwind = flip ? pair.R : pair.L;
      expect_flux_near(cfd::hllc_flux(pair.L, pair.R, n.nx, n.ny),
                       exact_euler_flux(upwind, n.nx, n.ny), flux_scale(pair.L, pair.R), 1e-15);
    }
  }
}

TEST(Flux, Slau2IsUpwindAtSupersonicFacesWithEqualNormalSpeed) {
  for (const Normal& n : test_normals()) {
    for (bool flip : {false, true}) {
      const StatePair pair = supersonic_pair(n, 2.5, 2.5, flip);
      const FaceState& upwind = flip ? pair.R : pair.L;
      expect_flux_near(cfd::slau2_flux(pair.L, pair.R, n.nx, n.ny),
                       exact_euler_flux(upwind, n.nx, n.ny), flux_scale(pair.L, pair.R), 1e-14);
    }
  }
}

TEST(Flux, Slau2UpwindsPressureAndTransportAtSupersonicFaces) {
  // With different normal speeds SLAU2's mass flux is the density-weighted SLAU average,
  //   mdot = rho_L (rho_L Vn_L + rho_R Vn_R)/(rho_L + rho_R)   (both Vn > c_bar),
  // not rho_L Vn_L. Everything else is upwind: p_face = p_L exactly, and the transported
  // quantities are those of the left state, so the downwind tangential velocity and enthalpy have
  // no influence.
  for (const Normal& n : test_normals()) {
    const StatePair pair = supersonic_pair(n, 3.0, 2.5, false);
    const FaceState &L = pair.L, &R = pair.R;
    const Flux F = cfd::slau2_flux(L, R, n.nx, n.ny);
    const double vn_L = L.u * n.nx + L.v * n.ny, vn_R = R.u * n.nx + R.v * n.ny;
    const Flux scale = flux_scale(L, R);
    EXPECT_NEAR(F.mass, L.rho * (L.rho * vn_L + R.rho * vn_R) / (L.rho + R.rho),
                1e-14 * scale.mass);
    EXPECT_NEAR(F.mom_x, F.mass * L.u + L.p * n.nx, 1e-14 * scale.mom_x);
    EXPECT_NEAR(F.mom_y, F.mass * L.v + L.p * n.ny, 1e-14 * scale.mom_y);
    EXPECT_NEAR(F.energy, F.mass * L.H, 1e-14 * scale.energy);

    FaceState R_changed = R;  // same rho, Vn, p, c downwind; other shear and enthalpy
    R_changed.u += 0.3 * -n.ny;
    R_changed.v += 0.3 * n.nx;
    R_changed.H *= 1.7;
    // Only round-off in R's Vn = u nx + v ny changes (an O(1) influence would show as O(0.1)).
    expect_flux_near(cfd::slau2_flux(L, R_changed, n.nx, n.ny), F, scale, 1e-15);
  }
}

TEST(Flux, RusanovDissipatesAtLeastAtTheFastestWaveSpeed) {
  // Rusanov is not upwind. Its mass-flux dissipation per unit density jump must be at least half
  // the spectral radius max(|Vn| + c); a smaller coefficient would be unstable.
  for (const Normal& n : test_normals()) {
    for (const StatePair& pair : test_state_pairs()) {
      if (pair.L.rho == pair.R.rho) continue;
      SCOPED_TRACE(pair.name);
      const FaceState &L = pair.L, &R = pair.R;
      const Flux F = cfd::rusanov_flux(L, R, n.nx, n.ny);
      const Flux F_L = exact_euler_flux(L, n.nx, n.ny), F_R = exact_euler_flux(R, n.nx, n.ny);
      const double dissipation = (0.5 * (F_L.mass + F_R.mass) - F.mass) / (R.rho - L.rho);
      const double spectral_radius = std::max(std::fabs(L.u * n.nx + L.v * n.ny) + L.c,
                                              std::fabs(R.u * n.nx + R.v * n.ny) + R.c);
      EXPECT_GE(dissipation, 0.5 * spectral_radius * (1.0 - 1e-12));
    }
    const StatePair pair = supersonic_pair(n, 3.0, 2.5, false);
    const Flux F = cfd::rusanov_flux(pair.L, pair.R, n.nx, n.ny);
    EXPECT_GT(std::fabs(F.mass - exact_euler_flux(pair.L, n.nx, n.ny).mass), 0.1);
  }
}

// --- SLAU2 evaluated by hand -----------------------------------------------------------------

// States chosen so that every intermediate is a short binary fraction (c = 1, so c_bar = 1 and
// m = Vn); c and H need not come from a gas model for the formula.
TEST(Flux, Slau2HandEvaluatedCompression) {
  const FaceState L{1.0, 0.5, 0.0, 1.0, 1.0, 3.0};
  const FaceState R{1.0, 0.5, 0.0, 0.5, 1.0, 2.0};
  // M_hat = sqrt((0.25 + 0.25)/2) = 0.5, chi = 0.25, g = 0, |Vn_bar| = 0.5:
  // mdot = (1 (0.5 + 0.5) + 1 (0.5 - 0.5) - 0.25 (0.5 - 1))/2 = 0.5625.
  // beta+(0.5) = 0.84375, beta-(0.5) = 0.15625, so the velocity term vanishes:
  // p~ = 0.75 + 0.5 * 0.6875 * 0.5 = 0.921875.
  const Flux F = cfd::slau2_flux(L, R, 1.0, 0.0);
  expect_hand_flux(F, {0.5625, 0.5625 * 0.5 + 0.921875, 0.0, 0.5625 * 3.0});
}

TEST(Flux, Slau2HandEvaluatedExpansion) {
  const FaceState L{1.0, -0.5, 0.0, 1.0, 1.0, 3.0};
  const FaceState R{1.0, 0.25, 0.0, 1.0, 1.0, 2.0};
  // m_L = -0.5, m_R = 0.25: g = 0.5 * 0.25 = 0.125, |Vn_bar| = 0.375,
  // |Vn|+ = 0.875 * 0.375 + 0.125 * 0.5 = 0.390625, |Vn|- = 0.875 * 0.375 + 0.125 * 0.25
  // = 0.359375; equal p, so mdot = ((-0.5 + 0.390625) + (0.25 - 0.359375))/2 = -0.109375
  // (without the g term it would be -0.125).
  // beta+(-0.5) = 0.15625, beta-(0.25) = 0.31640625, |V| scale = sqrt(0.15625):
  // p~ = 1 + sqrt(0.15625) (0.47265625 - 1) * 1 * 1.
  const double p_face = 1.0 - std::sqrt(0.15625) * 0.52734375;
  const Flux F = cfd::slau2_flux(L, R, 1.0, 0.0);
  expect_hand_flux(F, {-0.109375, -0.109375 * 0.25 + p_face, 0.0, -0.109375 * 2.0});
}

TEST(Flux, Slau2HandEvaluatedUnequalSoundSpeeds) {
  const FaceState L{1.0, 1.0, 0.0, 2.0, 1.0, 3.0};
  const FaceState R{3.0, 1.0, 0.0, 1.0, 3.0, 1.0};
  // c_bar = (1 + 3)/2 = 2 (the arithmetic mean), m_L = m_R = 0.5, |V| scale = 1, M_hat = 0.5,
  // chi = 0.25, |Vn_bar| = 1: mdot = (1 (1 + 1) + 3 (1 - 1) - (0.25/2)(1 - 2))/2 = 1.0625;
  // p~ = 1.5 + 0.5 (0.84375 - 0.15625)(2 - 1) = 1.84375.
  const Flux F = cfd::slau2_flux(L, R, 1.0, 0.0);
  expect_hand_flux(F, {1.0625, 1.0625 * 1.0 + 1.84375, 0.0, 1.0625 * 3.0});
}

// The speed scale of SLAU2 is the whole velocity, sqrt((|V_L|^2 + |V_R|^2)/2) (Kitamura & Shima
// 2013), tangential components included: the cases above have v = 0, where the normal
// speeds alone would give the same. Here |V_L| = |V_R| = 0.5 with normal speeds of 0.3 only.
TEST(Flux, Slau2HandEvaluatedWithTangentialVelocity) {
  // Compression: M_hat = 0.5, chi = 0.25 (normal speeds alone: 0.3, 0.49), |Vn_bar| = 0.3:
  // mdot = (1 (0.3 + 0.3) + 1 (0.3 - 0.3) - 0.25 (0.5 - 1))/2 = 0.3625; equal m, so
  // beta+ + beta- = 1 and p~ = 0.75 + 0.5 (0.71825 - 0.28175) 0.5 = 0.859125.
  const FaceState L{1.0, 0.3, 0.4, 1.0, 1.0, 3.0};
  const FaceState R{1.0, 0.3, 0.4, 0.5, 1.0, 2.0};
  const Flux F = cfd::slau2_flux(L, R, 1.0, 0.0);
  expect_hand_flux(F, {0.3625, 0.3625 * 0.3 + 0.859125, 0.3625 * 0.4, 0.3625 * 3.0});
  // Symmetric expansion at equal p: m_L = -0.3, m_R = 0.3, so mdot = 0, and
  // beta+(-0.3) = beta-(0.3) = 0.28175: p~ = 1 + 0.5 (0.5635 - 1) 1 1 = 0.78175 (the normal
  // speeds alone would give 1 - 0.3 * 0.4365 = 0.86905).
  const FaceState E_L{1.0, -0.3, 0.4, 1.0, 1.0, 3.0};
  const FaceState E_R{1.0, 0.3, -0.4, 1.0, 1.0, 3.0};
  const Flux G = cfd::slau2_flux(E_L, E_R, 1.0, 0.0);
  expect_hand_flux(G, {0.0, 0.78175, 0.0, 0.0});
}

// --- HLLC and Rusanov evaluated by hand -------------------------------------------------------

// Left: rho = 1, at rest normally, v = 2, p = 1, c = 1, E = H - p/rho = 4.
// Right: rho = 1, at rest, p = 0.5, c = 1, E = 2.
const FaceState kHandLeft{1.0, 0.0, 2.0, 1.0, 1.0, 5.0};
const FaceState kHandRight{1.0, 0.0, 0.0, 0.5, 1.0, 2.5};

TEST(Flux, HllcHandEvaluated) {
  // Davis speeds S_L = -1, S_R = 1; S* = (0.5 - 1)/(-1 - 1) = 0.25 >= 0: left star state,
  // rho*_L = 1 (-1 - 0)/(-1 - 0.25) = 0.8, p* = p_L + rho_L (S_L - u_L)(S* - u_L) = 0.75,
  // E*_L: rho*E* = 0.8 (4 + 0.25 (0.25 + 1/(-1))) = 3.05. Flux of the star state:
  // (rho* S*, rho* S*^2 + p*, rho* S* v, S* (rho*E* + p*)) = (0.2, 0.8, 0.4, 0.95).
  const Flux F = cfd::hllc_flux(kHandLeft, kHandRight, 1.0, 0.0);
  expect_hand_flux(F, {0.2, 0.8, 0.4, 0.95});
}

TEST(Flux, RusanovHandEvaluated) {
  // s_max = 1; central part (0, 0.75, 0, 0); U_R - U_L = (0, 0, -2, 2 - 4).
  const Flux F = cfd::rusanov_flux(kHandLeft, kHandRight, 1.0, 0.0);
  expect_hand_flux(F, {0.0, 0.75, 1.0, 1.0});
}

}  // namespace
