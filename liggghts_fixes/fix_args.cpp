#include "liggghts_fixes/fix_args.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

// clang-format off
#include "atom.h"
#include "error.h"
#include "fix.h"
// clang-format on

namespace cfddem {

namespace {
// " or 'gas'" for an or_else of "'gas'", nothing for none.
std::string also_accepted(const std::string& or_else) {
  return or_else.empty() ? "" : " or " + or_else;
}
}  // namespace

double parse_number(LAMMPS_NS::Error* error, LAMMPS_NS::Fix* fix, const std::string& keyword,
                    const char* text, const std::string& or_else) {
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text, &end);
  // Decimal only: strtod also reads hexadecimal ("0x10" = 16), which no script means.
  const bool hexadecimal = std::strpbrk(text, "xX") != nullptr;
  if (end == text || *end != '\0' || hexadecimal) {
    const std::string msg = "keyword '" + keyword + "' expects a number" + also_accepted(or_else) +
                            ", got '" + text + "'";
    error->fix_error(FLERR, fix, msg.c_str());
  }
  // strtod flags results beyond the range of a double, above and below (subnormals included).
  if (errno == ERANGE || !std::isfinite(value)) {
    const std::string msg = "keyword '" + keyword + "': '" + text +
                            "' is not a finite number within the range of a double (magnitude "
                            "0 or between 2.2e-308 and 1.8e308)";
    error->fix_error(FLERR, fix, msg.c_str());
  }
  return value;
}

void require_si_units(LAMMPS_NS::Error* error, LAMMPS_NS::Fix* fix, const char* unit_style) {
  if (unit_style != nullptr && std::strcmp(unit_style, "si") == 0) return;
  const std::string msg = std::string("needs 'units si' (the script has 'units ") +
                          (unit_style ? unit_style : "?") + "'): the gas models are in SI";
  error->fix_error(FLERR, fix, msg.c_str());
}

double parse_positive(LAMMPS_NS::Error* error, LAMMPS_NS::Fix* fix, const std::string& keyword,
                      const char* text, bool allow_zero, const std::string& or_else) {
  const double value = parse_number(error, fix, keyword, text, or_else);
  if (value < 0.0 || (!allow_zero && value == 0.0)) {
    const std::string msg = "keyword '" + keyword + "' expects a " +
                            (allow_zero ? "non-negative" : "positive") + " number" +
                            also_accepted(or_else) + ", got '" + text + "'";
    error->fix_error(FLERR, fix, msg.c_str());
  }
  return value;
}

bool parse_yes_no(LAMMPS_NS::Error* error, LAMMPS_NS::Fix* fix, const std::string& keyword,
                  const char* text) {
  const std::string value = text;
  if (value != "yes" && value != "no") {
    const std::string msg = "keyword '" + keyword + "' expects yes or no, got '" + value + "'";
    error->fix_error(FLERR, fix, msg.c_str());
  }
  return value == "yes";
}

void require_values(LAMMPS_NS::Error* error, LAMMPS_NS::Fix* fix, int narg, char** arg, int iarg,
                    int count) {
  if (iarg + 1 + count > narg) {
    const std::string msg = "keyword '" + std::string(arg[iarg]) + "' needs " +
                            std::to_string(count) + (count == 1 ? " value" : " values");
    error->fix_error(FLERR, fix, msg.c_str());
  }
}

long first_parcel_where(const LAMMPS_NS::Atom* atom, MPI_Comm world, int groupbit,
                        const std::function<bool(int)>& bad) {
  long first = LONG_MAX;
  for (int i = 0; i < atom->nlocal; ++i) {
    if ((atom->mask[i] & groupbit) && bad(i))
      first = std::min(first, static_cast<long>(atom->tag[i]));
  }
  MPI_Allreduce(MPI_IN_PLACE, &first, 1, MPI_LONG, MPI_MIN, world);
  return first == LONG_MAX ? -1 : first;
}

std::string message_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

void reject_unknown_keyword(LAMMPS_NS::Error* error, LAMMPS_NS::Fix* fix, const char* keyword,
                            const std::string& accepted) {
  const std::string msg =
      std::string("unknown keyword '") + keyword + "' (this fix takes " + accepted + ")";
  error->fix_error(FLERR, fix, msg.c_str());
}

void KeywordsSeen::require_first(LAMMPS_NS::Error* error, LAMMPS_NS::Fix* fix,
                                 const char* keyword) {
  for (const std::string& earlier : seen_) {
    if (earlier == keyword) {
      const std::string msg = "keyword '" + earlier + "' given twice";
      error->fix_error(FLERR, fix, msg.c_str());
    }
  }
  seen_.emplace_back(keyword);
}

}  // namespace cfddem
