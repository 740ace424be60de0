// cfddem: runs a case file, gas-only or coupled with LIGGGHTS when it has a [dem] section.
// Usage: cfddem CASE.toml [--set key=value]... [--out DIR]
// Exit codes: 0 done, 1 bad input (message names the file and key) or an error during the run
// (e.g. a file that cannot be written; summary.json records it), 3 the run went unphysical
// (message names time, cell and state; outputs written so far are kept and closed).

#include <mpi.h>

#include <csignal>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cfd/case_file.hpp"
#include "cfd/gas_case.hpp"
#include "cfd/output.hpp"
#include "coupling/dem_coupling.hpp"
#include "driver/code_version.hpp"
#include "driver/run.hpp"
#include "driver/run_settings.hpp"

namespace {

constexpr int kExitError = 1;
constexpr int kExitUnphysical = 3;

struct CommandLine {
  std::string case_path, out_dir;
  std::vector<std::string> overrides;
  bool help = false;     // -h / --help: print the usage, run nothing
  bool version = false;  // --version: print the code's version, run nothing
};

const char* kUsage =
    "usage: cfddem CASE.toml [--set key=value]... [--out DIR]\n"
    "  --set key=value   override any case-file key, e.g. --set grid.nx=400\n"
    "  --out DIR         write the outputs to DIR (default: output.dir or results/CASE)\n"
    "  -h, --help        print this and exit\n"
    "  --version         print the code's version (git describe at build time) and exit\n"
    "Every case-file key is in docs/case_file.md; exit 1: bad input, 3: the gas went unphysical.\n";

CommandLine parse_command_line(int argc, char** argv) {
  CommandLine line;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    // An empty value would be no override (--out "" used to write to the default directory).
    if ((arg == "--set" || arg == "--out") && (k + 1 >= argc || argv[k + 1][0] == '\0'))
      throw cfd::CaseError(std::string("command line: ") + arg + " needs a value\n" + kUsage);
    if (arg == "--set")
      line.overrides.emplace_back(argv[++k]);
    else if (arg == "--out" && !line.out_dir.empty())
      throw cfd::CaseError("command line: --out given twice ('" + line.out_dir + "', '" +
                           argv[k + 1] + "')");
    else if (arg == "--out")
      line.out_dir = argv[++k];
    else if (arg == "-h" || arg == "--help")
      line.help = true;
    else if (arg == "--version")
      line.version = true;
    else if (!arg.empty() && arg[0] == '-')
      throw cfd::CaseError("command line: unknown option '" + arg + "'\n" + kUsage);
    else if (line.case_path.empty())
      line.case_path = arg;
    else
      throw cfd::CaseError("command line: more than one case file ('" + line.case_path + "', '" +
                           arg + "')");
  }
  if (line.case_path.empty() && !line.help && !line.version)
    throw cfd::CaseError(std::string("command line: no case file\n") + kUsage);
  return line;
}

}  // namespace

int main(int argc, char** argv) {
  // Beyond the file-size limit a write then fails (EFBIG) and the output's check stops the run
  // with the file's name, instead of the signal killing the process mid-line.
  std::signal(SIGXFSZ, SIG_IGN);
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int exit_code = 0;
  try {
    const CommandLine line = parse_command_line(argc, argv);
    if (line.help || line.version) {
      if (rank == 0)
        std::cout << (line.help ? kUsage : std::string("cfddem ") + driver::kCodeVersion + "\n");
      MPI_Finalize();
      return 0;
    }
    cfd::CaseFile file(line.case_path);
    for (const auto& assignment : line.overrides) file.set_override(assignment);
    const cfd::GasCase gas_case = cfd::read_gas_case(file);
    if (rank == 0)
      for (const std::string& warning : gas_case.warnings)
        std::cerr << "cfddem: warning: " << warning << "\n";
    driver::RunSettings settings =
        driver::read_run_settings(file, line.out_dir, gas_case.t_impact, gas_case.solver.grid);
    if (rank == 0)
      for (const std::string& warning : settings.warnings)
        std::cerr << "cfddem: warning: " << warning << "\n";
    settings.code_version = driver::kCodeVersion;
    settings.case_file = std::filesystem::absolute(line.case_path).lexically_normal().string();
    settings.overrides = line.overrides;
    coupling::DemSettings dem;
    const bool coupled = coupling::read_dem_settings(file, dem);
    if (coupled && !gas_case.porosity.empty())
      file.fail("porosity",
                "[[porosity]] boxes and [dem] parcels cannot be combined: alpha_g comes from the "
                "parcels");
    // One LIGGGHTS dump file per interval: 1e5 of them is a unit too small, not a choice.
    if (coupled)
      driver::reject_too_many_files(file, "dem.dump_interval", dem.dump_interval, settings.t_end,
                                    1e5);
    file.reject_unused_keys();
    driver::Run run(gas_case, settings, coupled ? &dem : nullptr, MPI_COMM_WORLD);
    const std::string failure = run.run();
    if (!failure.empty()) {
      if (rank == 0)
        std::cerr << "cfddem: stopped: " << failure << "\n(outputs so far are in "
                  << settings.output_dir << ")\n";
      exit_code = kExitUnphysical;
    }
  } catch (const std::exception& error) {
    // Input errors are found identically on every rank, and errors found during the run are
    // raised on every rank (cfd::run_collectively): one message and a clean exit.
    if (rank == 0) std::cerr << "cfddem: error: " << error.what() << "\n";
    exit_code = kExitError;
  }
  cfd::release_output_library();
  MPI_Finalize();
  return exit_code;
}
