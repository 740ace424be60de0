#pragma once
// Plain, documented outputs of the gas solver (docs/outputs.md):
//   probes.csv            t, then NAME_p, NAME_T, NAME_u, NAME_v, NAME_rho, NAME_alpha_g per probe
//   final_centerline.csv  x, rho, u, v, p, T, alpha_g along the row nearest mid-height
//   fields.xdmf + fields_NNNN.h5   all cell fields, written in parallel, opening in ParaView
// All writers are collective: every rank calls them, rank 0 writes the text files.

#include <cstdio>
#include <string>
#include <vector>

#include "cfd/gas_solver.hpp"

namespace cfd {

/// A write that failed (full disk, file-size limit) shows only in the stream's error flag or when
/// the buffered bytes reach the file: these throw "PATH: cannot write (reason)" then, so that a
/// run stops instead of leaving a truncated file behind a summary that says "completed".
void flush_or_throw(std::FILE* file, const std::string& path);
void close_or_throw(std::FILE* file, const std::string& path);  // closes the file in any case

/// Closes what HDF5 still holds (a snapshot whose close failed) while MPI is running: call before
/// MPI_Finalize, or HDF5's exit handler touches a finalised MPI.
void release_output_library();

struct Probe {
  std::string name;
  double x, y;
};

/// Samples the cell that contains each probe point, every call appends one line to the CSV.
class ProbeRecorder {
 public:
  ProbeRecorder(const GasSolver& solver, std::vector<Probe> probes, const std::string& path);
  ~ProbeRecorder();
  ProbeRecorder(const ProbeRecorder&) = delete;
  ProbeRecorder& operator=(const ProbeRecorder&) = delete;
  void record(const GasSolver& solver);

 private:
  std::vector<Probe> probes_;
  std::vector<int> local_cell_;  // index into the solver's fields, -1 if another rank owns it
  std::vector<double> values_;
  std::string path_;
  std::FILE* file_ = nullptr;
};

void write_centerline(const GasSolver& solver, const std::string& path);

/// Pressure along the row of cells containing y, one CSV line per call: the first line is
/// `x,<x_0>,...` (cell centres), then `<t>,<p_0>,...` (e.g. the top wall for an x-t diagram).
class RowHistory {
 public:
  RowHistory(const GasSolver& solver, double y, const std::string& path);
  ~RowHistory();
  RowHistory(const RowHistory&) = delete;
  RowHistory& operator=(const RowHistory&) = delete;
  void record(const GasSolver& solver);

 private:
  int row_ = 0;
  std::string path_;
  std::FILE* file_ = nullptr;
};

/// Snapshots of all cell fields: one HDF5 file each, and an XDMF index rewritten after each so
/// that it stays valid if the run stops early; snapshots.csv lists `index,t`.
class FieldWriter {
 public:
  FieldWriter(std::string directory) : directory_(std::move(directory)) {}
  void write(const GasSolver& solver);
  int snapshots() const { return static_cast<int>(times_.size()); }

 private:
  void write_xdmf(const Grid& grid) const;
  std::string directory_;
  std::vector<double> times_;
};

}  // namespace cfd
