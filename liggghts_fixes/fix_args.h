// Small helpers that turn LIGGGHTS fix arguments into values, with errors that name the fix,
// the keyword and the offending text (LIGGGHTS' own Error::fix_error format).
#pragma once

#include <mpi.h>

#include <functional>
#include <string>
#include <vector>

namespace LAMMPS_NS {
class Atom;
class Fix;
class Error;
}  // namespace LAMMPS_NS

namespace cfddem {

// Stops the run via error->fix_error (collective) unless `text` is a finite number. `or_else`
// names what else the keyword takes (e.g. "'gas'"), for the message; the caller checks for it.
double parse_number(LAMMPS_NS::Error* error, LAMMPS_NS::Fix* fix, const std::string& keyword,
                    const char* text, const std::string& or_else = "");

// As parse_number, and also requires value > 0 (or >= 0 with allow_zero).
double parse_positive(LAMMPS_NS::Error* error, LAMMPS_NS::Fix* fix, const std::string& keyword,
                      const char* text, bool allow_zero = false, const std::string& or_else = "");

// true for "yes", false for "no"; stops otherwise.
bool parse_yes_no(LAMMPS_NS::Error* error, LAMMPS_NS::Fix* fix, const std::string& keyword,
                  const char* text);

// Requires `units si` (unit_style is LIGGGHTS' Update::unit_style): the gas models, the fields'
// keywords and the coupling are in SI, and other units would be read as SI without a word.
void require_si_units(LAMMPS_NS::Error* error, LAMMPS_NS::Fix* fix, const char* unit_style);

// The keywords a fix's arguments gave so far: a keyword given twice stops with an error naming it
// (the later value would otherwise win without a word).
class KeywordsSeen {
 public:
  void require_first(LAMMPS_NS::Error* error, LAMMPS_NS::Fix* fix, const char* keyword);

 private:
  std::vector<std::string> seen_;
};

// The smallest ID of the parcels in `groupbit`, over all ranks of `world` (collective), for which
// bad(i) holds (i a local atom index), or -1 if there is none: for errors that name the parcel.
long first_parcel_where(const LAMMPS_NS::Atom* atom, MPI_Comm world, int groupbit,
                        const std::function<bool(int)>& bad);

// A number in a message, "%.3g" (std::to_string's "%f" writes 1e300 with 301 digits).
std::string message_number(double value);

// Stops with "unknown keyword 'K' (this fix takes A, B, ...)": `accepted` lists the fix's keywords.
void reject_unknown_keyword(LAMMPS_NS::Error* error, LAMMPS_NS::Fix* fix, const char* keyword,
                            const std::string& accepted);

// Requires that `count` values follow the keyword arg[iarg]; stops otherwise.
void require_values(LAMMPS_NS::Error* error, LAMMPS_NS::Fix* fix, int narg, char** arg, int iarg,
                    int count);

}  // namespace cfddem
