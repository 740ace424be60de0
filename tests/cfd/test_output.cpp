// The solver's outputs (docs/outputs.md) hold the cells they name. Every cell of a grid with
// dx != dy (so that a y index computed with dx, or an x index with dy, lands elsewhere) holds
// values that encode its (i, j), and x_min, y_min != 0:
//  - probes.csv: each probe has the six fields of the cell containing its point, in the
//    documented column order (p, T, u, v, rho, alpha_g), also on a slab boundary with 2 ranks;
//  - row_history.csv: the cell centres, then the pressure of the row containing its y;
//  - final_centerline.csv: the row j = ny / 2, columns x, rho, u, v, p, T, alpha_g;
//  - fields.xdmf: origin (y_min, x_min), spacing (dy, dx) and node counts (ny + 1, nx + 1), slowest
//    axis first as XDMF's 2DCoRectMesh reads them, and fields_0000.h5 datasets [ny][nx], x
//    fastest.

#include <gtest/gtest.h>
#include <hdf5.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cfd/gas_model.hpp"
#include "cfd/gas_solver.hpp"
#include "cfd/output.hpp"
#include "support/mpi_rank.hpp"

namespace {

constexpr int kNx = 8, kNy = 4;
constexpr double kXMin = 1.0, kXMax = 1.8, kYMin = 0.5, kYMax = 0.6;  // dx = 0.1, dy = 0.025
constexpr double kR = 287.05;

// Each rank count writes its own files: ctest may run the 1- and 2-rank tests at once.
std::string output_path(const std::string& name) {
  int ranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  return "test_output_" + std::to_string(ranks) + "ranks_" + name;
}

cfd::Grid grid() { return cfd::Grid{kNx, kNy, kXMin, kXMax, kYMin, kYMax}; }

// The fields of cell (i, j): each differs from cell to cell and from field to field.
struct CellValues {
  double p, T, u, v, rho, alpha_g;
};
CellValues cell_values(int i, int j) {
  const double rho = 1.0 + 0.05 * i + 0.01 * j;
  const double p = 1.0e5 + 1000.0 * i + 10.0 * j;
  return {p, p / (rho * kR), 10.0 * i + j, -(5.0 * j + i), rho, 0.5 + 0.1 * j + 0.01 * i};
}
int column_of(double x) { return static_cast<int>(std::floor((x - kXMin) / grid().dx())); }
int row_of(double y) { return static_cast<int>(std::floor((y - kYMin) / grid().dy())); }

std::unique_ptr<cfd::GasSolver> make_solver() {
  cfd::GasSolverConfig config;
  config.grid = grid();
  config.gas = cfd::CaloricallyPerfectGas{1.4, kR};
  auto solver = std::make_unique<cfd::GasSolver>(config, MPI_COMM_WORLD);
  solver->set_alpha_g(
      [](double x, double y) { return cell_values(column_of(x), row_of(y)).alpha_g; });
  solver->set_state([](double x, double y) {
    const CellValues c = cell_values(column_of(x), row_of(y));
    return cfd::GasPrimitive{c.rho, c.u, c.v, c.p};
  });
  return solver;
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream file(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(file, line);) {
    std::vector<std::string> cells;
    std::stringstream stream(line);
    for (std::string cell; std::getline(stream, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

void expect_relative(double actual, double expected, const std::string& what) {
  EXPECT_NEAR(actual, expected, 1e-9 * std::abs(expected)) << what;
}

TEST(Output, ProbesHoldTheFieldsOfTheCellContainingThePoint) {
  auto solver = make_solver();
  // Inside a cell, on the slab boundary of 2 ranks (x = 1.4: cell 4), the two far corners.
  const std::vector<cfd::Probe> probes = {{"a", 1.35, 0.56},
                                          {"b", 1.4, 0.526},
                                          {"low", kXMin, kYMin},
                                          {"high", kXMax, kYMax},
                                          {"c", 1.71, 0.549}};
  const std::string path = output_path("probes.csv");
  {
    cfd::ProbeRecorder recorder(*solver, probes, path);
    recorder.record(*solver);
  }
  if (cfd_test::world_rank() != 0) return;
  const auto rows = read_csv(path);
  ASSERT_EQ(rows.size(), 2u);
  ASSERT_EQ(rows[1].size(), 1 + 6 * probes.size());
  EXPECT_EQ(rows[0][1], "a_p");
  EXPECT_EQ(rows[0][6], "a_alpha_g");
  for (size_t k = 0; k < probes.size(); ++k) {
    const int i = std::min(kNx - 1, column_of(probes[k].x));
    const int j = std::min(kNy - 1, row_of(probes[k].y));
    const CellValues c = cell_values(i, j);
    const double expected[] = {c.p, c.T, c.u, c.v, c.rho, c.alpha_g};
    for (int f = 0; f < 6; ++f)
      expect_relative(
          std::stod(rows[1][1 + 6 * k + f]), expected[f],
          rows[0][1 + 6 * k + f] + " (cell " + std::to_string(i) + ", " + std::to_string(j) + ")");
  }
}

TEST(Output, RowHistoryIsThePressureOfTheRowContainingY) {
  auto solver = make_solver();
  const std::string path = output_path("row_history.csv");
  const double y = 0.556;  // row 2 (a y index taken with dx would be row 0)
  {
    cfd::RowHistory history(*solver, y, path);
    history.record(*solver);
  }
  if (cfd_test::world_rank() != 0) return;
  const auto rows = read_csv(path);
  ASSERT_EQ(rows.size(), 2u);
  ASSERT_EQ(rows[0].size(), kNx + 1u);
  ASSERT_EQ(rows[1].size(), kNx + 1u);
  EXPECT_EQ(rows[0][0], "x");
  for (int i = 0; i < kNx; ++i) {
    expect_relative(std::stod(rows[0][1 + i]), grid().x_centre(i),
                    "x of column " + std::to_string(i));
    expect_relative(std::stod(rows[1][1 + i]), cell_values(i, row_of(y)).p,
                    "p of column " + std::to_string(i));
  }
}

TEST(Output, CenterlineIsTheMidHeightRowInTheDocumentedColumns) {
  auto solver = make_solver();
  const std::string path = output_path("centerline.csv");
  cfd::write_centerline(*solver, path);
  if (cfd_test::world_rank() != 0) return;
  const auto rows = read_csv(path);
  ASSERT_EQ(rows.size(), kNx + 1u);
  const std::vector<std::string> header = {"x", "rho", "u", "v", "p", "T", "alpha_g"};
  EXPECT_EQ(rows[0], header);
  const int j = kNy / 2;
  for (int i = 0; i < kNx; ++i) {
    const CellValues c = cell_values(i, j);
    const double expected[] = {grid().x_centre(i), c.rho, c.u, c.v, c.p, c.T, c.alpha_g};
    ASSERT_EQ(rows[1 + i].size(), 7u);
    for (int k = 0; k < 7; ++k)
      expect_relative(std::stod(rows[1 + i][k]), expected[k],
                      header[k] + " of column " + std::to_string(i));
  }
}

TEST(Output, XdmfGeometryAndHdf5LayoutPlaceEveryCell) {
  auto solver = make_solver();
  const std::string directory = output_path("fields");
  if (cfd_test::world_rank() == 0) std::filesystem::create_directories(directory);
  MPI_Barrier(MPI_COMM_WORLD);
  cfd::FieldWriter writer(directory);
  writer.write(*solver);
  if (cfd_test::world_rank() != 0) return;

  std::ifstream xdmf_file(directory + "/fields.xdmf");
  std::stringstream xdmf;
  xdmf << xdmf_file.rdbuf();
  const std::string text = xdmf.str();
  EXPECT_NE(text.find("TopologyType=\"2DCoRectMesh\" Dimensions=\"5 9\""), std::string::npos)
      << text;
  // Origin, then spacing, y before x.
  EXPECT_NE(text.find(">0.5 1</DataItem>"), std::string::npos) << text;
  EXPECT_NE(text.find(">0.025 0.1</DataItem>"), std::string::npos) << text;
  EXPECT_NE(text.find("Dimensions=\"4 8\""), std::string::npos) << text;

  const hid_t file = H5Fopen((directory + "/fields_0000.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const char* names[] = {"p", "T", "u", "v", "rho", "alpha_g"};
  for (int f = 0; f < 6; ++f) {
    std::vector<double> values(kNx * kNy);
    const hid_t dataset = H5Dopen2(file, names[f], H5P_DEFAULT);
    ASSERT_GE(dataset, 0) << names[f];
    EXPECT_GE(H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
    H5Dclose(dataset);
    for (int j = 0; j < kNy; ++j)
      for (int i = 0; i < kNx; ++i) {
        const CellValues c = cell_values(i, j);
        const double expected[] = {c.p, c.T, c.u, c.v, c.rho, c.alpha_g};
        EXPECT_NEAR(values[j * kNx + i], expected[f], 1e-12 * std::abs(expected[f]))
            << names[f] << " of cell (" << i << ", " << j << ")";
      }
  }
  H5Fclose(file);
}

}  // namespace
