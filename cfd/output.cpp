#include "cfd/output.hpp"

#include <hdf5.h>
#include <sys/resource.h>
#include <sys/statvfs.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "cfd/collective.hpp"
#include "cfd/format.hpp"

namespace cfd {

namespace {

// The cell fields the outputs write, in the order of the snapshots and final_centerline.csv.
struct OutputField {
  const char* name;
  const std::vector<double>& (GasSolver::*values)() const;
};
constexpr OutputField kFields[] = {{"rho", &GasSolver::rho}, {"u", &GasSolver::u},
                                   {"v", &GasSolver::v},     {"p", &GasSolver::p},
                                   {"T", &GasSolver::T},     {"alpha_g", &GasSolver::alpha_g}};
constexpr int kFieldCount = static_cast<int>(std::size(kFields));
// probes.csv's order of them (docs/outputs.md): p, T, u, v, rho, alpha_g.
constexpr int kProbeOrder[kFieldCount] = {3, 4, 1, 2, 0, 5};

// The solver's arrays of the fields in the order of kFields, or permuted by `order`.
std::array<const std::vector<double>*, kFieldCount> field_arrays(const GasSolver& solver,
                                                                 const int* order = nullptr) {
  std::array<const std::vector<double>*, kFieldCount> arrays{};
  for (int f = 0; f < kFieldCount; ++f) {
    // The element first, then the call: GCC 12's -fsanitize=bounds miscompiles a call through a
    // member function pointer read from an array element, (obj.*array[i].member)(), with a
    // garbage index (a false out-of-bounds report, or the wrong element called).
    const OutputField& field = kFields[order ? order[f] : f];
    arrays[f] = &(solver.*field.values)();
  }
  return arrays;
}

// The HDF5 file of snapshot `index`, relative to the output directory (the XDMF names it so).
std::string snapshot_file(size_t index) {
  char name[64];
  std::snprintf(name, sizeof name, "fields_%04zu.h5", index);
  return name;
}

// Collective: a failure on rank 0 is thrown on every rank.
std::FILE* open_on_root(const GasSolver& solver, const std::string& path) {
  std::FILE* file = nullptr;
  run_collectively(solver.comm(), [&] {
    if (solver.rank() != 0) return;
    file = std::fopen(path.c_str(), "w");
    if (file == nullptr) throw std::runtime_error(path + ": cannot open for writing");
  });
  return file;
}

// HDF5 (1.10) crashes when it is closed after a file whose own close failed, as on a full disk
// or beyond the file-size limit (`ulimit -f`): a snapshot that cannot fit is refused before
// HDF5 creates it. `bytes` is its size with a margin for HDF5's metadata.
void require_room_for(const std::string& path, const std::string& directory, double bytes) {
  struct statvfs disk {};
  if (statvfs(directory.c_str(), &disk) == 0) {
    const double free_bytes =
        static_cast<double>(disk.f_bavail) * static_cast<double>(disk.f_frsize);
    if (free_bytes < bytes)
      throw std::runtime_error(path + ": cannot write: it needs " + format_number(bytes / 1e6) +
                               " MB and the disk has " + format_number(free_bytes / 1e6) +
                               " MB free");
  }
  struct rlimit limit {};
  if (getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY &&
      static_cast<double>(limit.rlim_cur) < bytes)
    throw std::runtime_error(path + ": cannot write: it needs " + format_number(bytes / 1e6) +
                             " MB, beyond the file-size limit (ulimit -f) of " +
                             format_number(static_cast<double>(limit.rlim_cur) / 1e6) + " MB");
}

std::runtime_error write_error(const std::string& path) {
  return std::runtime_error(path + ": cannot write (" + std::strerror(errno) + ")");
}

// Appends "t,value,value,..." to a history file open on rank 0 (nullptr elsewhere) and flushes it;
// a failed write is an error on every rank.
void append_time_row(const GasSolver& solver, std::FILE* file, const std::string& path,
                     const std::vector<double>& values, const char* value_format) {
  run_collectively(solver.comm(), [&] {
    if (file == nullptr) return;
    std::fprintf(file, "%.10e", solver.time());
    for (double value : values) std::fprintf(file, value_format, value);
    std::fprintf(file, "\n");
    flush_or_throw(file, path);
  });
}

}  // namespace

void flush_or_throw(std::FILE* file, const std::string& path) {
  if (std::fflush(file) != 0 || std::ferror(file)) throw write_error(path);
}

void close_or_throw(std::FILE* file, const std::string& path) {
  const bool failed = std::ferror(file) != 0;
  if (std::fclose(file) != 0 || failed) throw write_error(path);
}

void release_output_library() { H5close(); }

ProbeRecorder::ProbeRecorder(const GasSolver& solver, std::vector<Probe> probes,
                             const std::string& path)
    : probes_(std::move(probes)), path_(path) {
  const Grid& grid = solver.grid();
  for (const auto& probe : probes_) {
    if (probe.x < grid.x_min || probe.x > grid.x_max || probe.y < grid.y_min ||
        probe.y > grid.y_max)
      throw std::invalid_argument("probe '" + probe.name + "' at (" + format_number(probe.x) +
                                  ", " + format_number(probe.y) + ") lies outside the domain");
    const int i = std::min(grid.nx - 1, static_cast<int>((probe.x - grid.x_min) / grid.dx()));
    const int j = std::min(grid.ny - 1, static_cast<int>((probe.y - grid.y_min) / grid.dy()));
    local_cell_.push_back(solver.slab().owns_column(i) ? solver.index(i - solver.slab().i_begin, j)
                                                       : -1);
  }
  values_.resize(kFieldCount * probes_.size());
  file_ = open_on_root(solver, path);
  run_collectively(solver.comm(), [&] {
    if (file_ == nullptr) return;
    std::fprintf(file_, "t");
    for (const auto& probe : probes_)
      for (const int f : kProbeOrder)
        std::fprintf(file_, ",%s_%s", probe.name.c_str(), kFields[f].name);
    std::fprintf(file_, "\n");
    flush_or_throw(file_, path_);
  });
}

ProbeRecorder::~ProbeRecorder() {
  if (file_ != nullptr) std::fclose(file_);
}

void ProbeRecorder::record(const GasSolver& solver) {
  std::fill(values_.begin(), values_.end(), 0.0);
  const auto fields = field_arrays(solver, kProbeOrder);
  for (size_t k = 0; k < probes_.size(); ++k)
    if (local_cell_[k] >= 0)
      for (int f = 0; f < kFieldCount; ++f)
        values_[kFieldCount * k + f] = (*fields[f])[local_cell_[k]];
  // Exactly one rank owns each probe, so a sum gathers them.
  MPI_Reduce(solver.rank() == 0 ? MPI_IN_PLACE : values_.data(), values_.data(),
             static_cast<int>(values_.size()), MPI_DOUBLE, MPI_SUM, 0, solver.comm());
  append_time_row(solver, file_, path_, values_, ",%.10e");
}

namespace {

// Gathers, on rank 0, `columns` values per cell of row j (x order) filled by `fill(i_local, out)`.
template <class Fill>
std::vector<double> gather_row(const GasSolver& solver, int columns, Fill fill) {
  const Grid& grid = solver.grid();
  const Slab& slab = solver.slab();
  std::vector<double> local(static_cast<size_t>(columns) * slab.nx_local);
  for (int i = 0; i < slab.nx_local; ++i) fill(i, &local[static_cast<size_t>(columns) * i]);
  std::vector<int> counts(solver.ranks()), offsets(solver.ranks());
  for (int r = 0; r < solver.ranks(); ++r) {
    const Slab& other = solver.slab_of(r);
    counts[r] = columns * other.nx_local;
    offsets[r] = columns * other.i_begin;
  }
  std::vector<double> all(solver.rank() == 0 ? static_cast<size_t>(columns) * grid.nx : 0);
  MPI_Gatherv(local.data(), static_cast<int>(local.size()), MPI_DOUBLE, all.data(), counts.data(),
              offsets.data(), MPI_DOUBLE, 0, solver.comm());
  return all;
}

}  // namespace

RowHistory::RowHistory(const GasSolver& solver, double y, const std::string& path) : path_(path) {
  const Grid& grid = solver.grid();
  if (y < grid.y_min || y > grid.y_max)
    throw std::invalid_argument("output.row_history_y = " + format_number(y) +
                                " lies outside the domain");
  row_ = std::min(grid.ny - 1, static_cast<int>((y - grid.y_min) / grid.dy()));
  file_ = open_on_root(solver, path);
  run_collectively(solver.comm(), [&] {
    if (file_ == nullptr) return;
    std::fprintf(file_, "x");
    for (int i = 0; i < grid.nx; ++i) std::fprintf(file_, ",%.8e", grid.x_centre(i));
    std::fprintf(file_, "\n");
    flush_or_throw(file_, path_);
  });
}

RowHistory::~RowHistory() {
  if (file_ != nullptr) std::fclose(file_);
}

void RowHistory::record(const GasSolver& solver) {
  const std::vector<double> p = gather_row(
      solver, 1, [&](int i, double* out) { out[0] = solver.p()[solver.index(i, row_)]; });
  append_time_row(solver, file_, path_, p, ",%.7e");
}

void write_centerline(const GasSolver& solver, const std::string& path) {
  const Grid& grid = solver.grid();
  const int j = std::min(grid.ny - 1, static_cast<int>(0.5 * grid.ny));  // nearest mid-height
  constexpr int kColumns = 1 + kFieldCount;
  const auto fields = field_arrays(solver);
  const std::vector<double> all = gather_row(solver, kColumns, [&](int i, double* out) {
    out[0] = grid.x_centre(solver.slab().i_begin + i);
    for (int f = 0; f < kFieldCount; ++f) out[1 + f] = (*fields[f])[solver.index(i, j)];
  });
  std::FILE* file = open_on_root(solver, path);
  run_collectively(solver.comm(), [&] {
    if (file == nullptr) return;
    std::fprintf(file, "x");
    for (const OutputField& field : kFields) std::fprintf(file, ",%s", field.name);
    std::fprintf(file, "\n");
    for (int i = 0; i < grid.nx; ++i) {
      for (int k = 0; k < kColumns; ++k)
        std::fprintf(file, k == 0 ? "%.10e" : ",%.10e", all[kColumns * i + k]);
      std::fprintf(file, "\n");
    }
    close_or_throw(file, path);
  });
}

void FieldWriter::write(const GasSolver& solver) {
  const Grid& grid = solver.grid();
  const Slab& slab = solver.slab();
  const std::string path = directory_ + "/" + snapshot_file(static_cast<size_t>(snapshots()));
  constexpr double kMetadataBytes = 65536.0;
  const double bytes = 6.0 * sizeof(double) * grid.nx * grid.ny + kMetadataBytes;
  run_collectively(solver.comm(), [&] {
    if (solver.rank() == 0) require_room_for(path, directory_, bytes);
  });
  // HDF5's own error stack would be printed by every rank; the run's message names the file.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);

  hid_t access = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_mpio(access, solver.comm(), MPI_INFO_NULL);
  hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access);
  H5Pclose(access);
  run_collectively(solver.comm(), [&] {
    if (file < 0) throw std::runtime_error(path + ": cannot create HDF5 file");
  });

  // Datasets are [ny][nx], x fastest; each rank writes its slab of columns. The calls are
  // collective: a rank whose write fails goes on with the others' calls, and the failure is
  // raised on every rank once the file is closed.
  bool written = true;
  const hsize_t global[2] = {static_cast<hsize_t>(grid.ny), static_cast<hsize_t>(grid.nx)};
  const hsize_t count[2] = {static_cast<hsize_t>(grid.ny), static_cast<hsize_t>(slab.nx_local)};
  const hsize_t start[2] = {0, static_cast<hsize_t>(slab.i_begin)};
  hid_t file_space = H5Screate_simple(2, global, nullptr);
  hid_t memory_space = H5Screate_simple(2, count, nullptr);
  H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  hid_t transfer = H5Pcreate(H5P_DATASET_XFER);
  H5Pset_dxpl_mpio(transfer, H5FD_MPIO_COLLECTIVE);
  std::vector<double> buffer(count[0] * count[1]);
  const auto fields = field_arrays(solver);
  for (int f = 0; f < kFieldCount; ++f) {
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < slab.nx_local; ++i)
        buffer[static_cast<size_t>(j) * slab.nx_local + i] = (*fields[f])[solver.index(i, j)];
    hid_t dataset = H5Dcreate2(file, kFields[f].name, H5T_NATIVE_DOUBLE, file_space, H5P_DEFAULT,
                               H5P_DEFAULT, H5P_DEFAULT);
    written &= dataset >= 0 && H5Dwrite(dataset, H5T_NATIVE_DOUBLE, memory_space, file_space,
                                        transfer, buffer.data()) >= 0;
    written &= H5Dclose(dataset) >= 0;
  }
  const double time = solver.time();
  hid_t scalar = H5Screate(H5S_SCALAR);
  hid_t attribute = H5Acreate2(file, "time", H5T_NATIVE_DOUBLE, scalar, H5P_DEFAULT, H5P_DEFAULT);
  written &= attribute >= 0 && H5Awrite(attribute, H5T_NATIVE_DOUBLE, &time) >= 0;
  written &= H5Aclose(attribute) >= 0;
  H5Sclose(scalar);
  H5Pclose(transfer);
  H5Sclose(memory_space);
  H5Sclose(file_space);
  written &= H5Fclose(file) >= 0;
  run_collectively(solver.comm(), [&] {
    if (!written) throw std::runtime_error(path + ": cannot write the HDF5 file (disk full?)");
  });

  times_.push_back(time);
  run_collectively(solver.comm(), [&] {
    if (solver.rank() != 0) return;
    write_xdmf(grid);
    const std::string index_path = directory_ + "/snapshots.csv";
    std::FILE* index = std::fopen(index_path.c_str(), times_.size() == 1 ? "w" : "a");
    if (index == nullptr) throw std::runtime_error(index_path + ": cannot open for writing");
    if (times_.size() == 1) std::fprintf(index, "index,t\n");
    std::fprintf(index, "%d,%.10e\n", snapshots() - 1, time);
    close_or_throw(index, index_path);
  });
}

void FieldWriter::write_xdmf(const Grid& grid) const {
  const std::string path = directory_ + "/fields.xdmf";
  std::ofstream xdmf(path);
  if (!xdmf) throw std::runtime_error(path + ": cannot open for writing");
  xdmf.precision(12);
  xdmf << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
       << "<Grid Name=\"gas\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (size_t s = 0; s < times_.size(); ++s) {
    const std::string name = snapshot_file(s);
    xdmf << "<Grid Name=\"step\" GridType=\"Uniform\">\n<Time Value=\"" << times_[s] << "\"/>\n"
         << "<Topology TopologyType=\"2DCoRectMesh\" Dimensions=\"" << grid.ny + 1 << " "
         << grid.nx + 1 << "\"/>\n<Geometry GeometryType=\"ORIGIN_DXDY\">\n"
         << "<DataItem Dimensions=\"2\" Format=\"XML\">" << grid.y_min << " " << grid.x_min
         << "</DataItem>\n<DataItem Dimensions=\"2\" Format=\"XML\">" << grid.dy() << " "
         << grid.dx() << "</DataItem>\n</Geometry>\n";
    for (const OutputField& field : kFields)
      xdmf << "<Attribute Name=\"" << field.name << "\" Center=\"Cell\"><DataItem Dimensions=\""
           << grid.ny << " " << grid.nx << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
           << name << ":/" << field.name << "</DataItem></Attribute>\n";
    xdmf << "</Grid>\n";
  }
  xdmf << "</Grid>\n</Domain>\n</Xdmf>\n";
  xdmf.close();
  if (!xdmf) throw write_error(path);
}

}  // namespace cfd
