#pragma once
// The structured Cartesian grid and its split into x-slabs, one per MPI rank.

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace cfd {

/// Ghost layers around every slab: enough for the widest reconstruction stencil.
constexpr int kGhostLayers = 2;

/// Uniform Cartesian grid of nx * ny cells on [x_min, x_max] x [y_min, y_max]; ny = 1 is 1-D.
struct Grid {
  int nx = 1, ny = 1;
  double x_min = 0.0, x_max = 1.0, y_min = 0.0, y_max = 1.0;

  double dx() const { return (x_max - x_min) / nx; }
  double dy() const { return (y_max - y_min) / ny; }
  double cell_volume() const { return dx() * dy(); }  // area: volume per unit depth in 2-D
  double x_centre(int i) const { return x_min + (i + 0.5) * dx(); }
  double y_centre(int j) const { return y_min + (j + 0.5) * dy(); }
  bool is_1d() const { return ny == 1; }
};

/// The columns [i_begin, i_begin + nx_local) of the global grid that one rank owns.
struct Slab {
  int i_begin = 0, nx_local = 0;

  /// Even split of nx columns over `ranks` ranks; the first nx % ranks slabs get one more column.
  static Slab of_rank(const Grid& grid, int rank, int ranks) {
    const int base = grid.nx / ranks, extra = grid.nx % ranks;
    Slab slab;
    slab.nx_local = base + (rank < extra ? 1 : 0);
    slab.i_begin = rank * base + (rank < extra ? rank : extra);
    if (base < kGhostLayers)  // the smallest slab: same verdict on every rank
      throw std::invalid_argument("grid.nx = " + std::to_string(grid.nx) + " is too small for " +
                                  std::to_string(ranks) + " MPI ranks (each needs at least " +
                                  std::to_string(kGhostLayers) + " columns)");
    return slab;
  }
  bool owns_column(int i_global) const {
    return i_global >= i_begin && i_global < i_begin + nx_local;
  }
};

/// The slabs of all ranks: even (of_rank) without cuts, else split at the cell faces nearest to
/// the x positions `x_cuts` (ranks - 1 of them, increasing), e.g. to balance gas and DEM work.
/// A serial run ignores the cuts, so one case file serves both.
inline std::vector<Slab> decompose(const Grid& grid, int ranks, const std::vector<double>& x_cuts) {
  std::vector<Slab> slabs;
  if (x_cuts.empty() || ranks == 1) {
    for (int r = 0; r < ranks; ++r) slabs.push_back(Slab::of_rank(grid, r, ranks));
    return slabs;
  }
  if (static_cast<int>(x_cuts.size()) != ranks - 1)
    throw std::invalid_argument("parallel.x_cuts has " + std::to_string(x_cuts.size()) +
                                " cuts for " + std::to_string(ranks) +
                                " MPI ranks (needs ranks - 1)");
  int first = 0;
  for (int r = 0; r < ranks; ++r) {
    const int end = r + 1 < ranks
                        ? static_cast<int>(std::lround((x_cuts[r] - grid.x_min) / grid.dx()))
                        : grid.nx;
    if (end - first < kGhostLayers)
      throw std::invalid_argument("parallel.x_cuts leaves rank " + std::to_string(r) +
                                  " fewer than " + std::to_string(kGhostLayers) +
                                  " columns (cuts must increase inside the domain)");
    slabs.push_back(Slab{first, end - first});
    first = end;
  }
  return slabs;
}

}  // namespace cfd
