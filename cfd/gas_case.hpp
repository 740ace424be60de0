#pragma once
// Reading the gas-solver part of a case file: [grid], [gas], [numerics], [boundary.*], [initial],
// [[porosity]]. Every value is checked here, so a bad case stops before anything runs.

#include <functional>
#include <string>
#include <vector>

#include "cfd/case_file.hpp"
#include "cfd/gas_solver.hpp"

namespace cfd {

/// A rigid porous box: alpha_g inside, 1 outside, with tanh edges of `edge_width` (0 = sharp).
struct PorosityBox {
  double x_min, x_max, y_min, y_max, alpha_g, edge_width;
  double alpha_at(double x, double y) const;
  /// How far into the box s lies along one axis [lo, hi]: 1 inside, 0 outside, smoothed by tanh
  /// over edge_width (alpha_at is alpha_g where the product of both axes' is 1).
  double inside(double s, double lo, double hi) const;
};

struct GasCase {
  GasSolverConfig solver;
  std::function<GasPrimitive(double x, double y)> initial_state;
  std::vector<PorosityBox> porosity;
  /// For an initial shock with [initial] impact_x: when it reaches x = impact_x (the time origin
  /// of the validation plots); negative if not defined.
  double t_impact = -1.0;
  /// Keys that are valid but have no effect with the other choices (e.g. a MUSCL kappa with the
  /// van Leer limiter), as "CASE.toml: key '...': ..." lines for the driver to print. Kept rather
  /// than rejected so that --set can switch a scheme in a case file that sets the other's keys.
  std::vector<std::string> warnings;
  double alpha_g_at(double x, double y) const;  // product of the boxes' fields
};

GasCase read_gas_case(const CaseFile& file);

/// The gas model named by [gas] model.
GasModel read_gas_model(const CaseFile& file);
/// A state table {rho, p, T, u, v}: exactly two of rho, p, T; u, v default to 0.
GasPrimitive read_gas_state(const CaseFile& file, const std::string& key, const GasModel& gas);

}  // namespace cfd
