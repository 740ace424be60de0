// Registration of our fix styles with Debian's packaged LIGGGHTS 3.8.0.
//
// LIGGGHTS creates fixes by looking the style name up in Modify::fix_map (name -> creator
// function), which is filled from the compiled-in style list and is a *private* member. We cannot
// rebuild the library, so we insert our creators into that map.
//
// How we reach a private member without undefined behaviour: C++17 [temp.explicit]/14 says the
// usual access checks do not apply to names used in an explicit instantiation. So the explicit
// instantiation of ExposeMember<&Modify::fix_map> below may name the private member; the class
// template defines a friend function that hands that pointer-to-member out, and we find that
// friend through argument-dependent lookup on its tag type. Nothing is reinterpreted: we get the
// real pointer-to-member and use the map exactly as Modify::add_fix does.
//
// This is the ONLY place in the project that relies on LIGGGHTS' private layout.

#include "liggghts_fixes/register_fixes.h"

#include <map>
#include <string>

// clang-format off
#include "lammps.h"
#include "lmptype.h"
#include "modify.h"
// clang-format on

#include "liggghts_fixes/fix_gas_drag.h"
#include "liggghts_fixes/fix_gas_field.h"
#include "liggghts_fixes/fix_gas_field_prescribed.h"
#include "liggghts_fixes/fix_gas_heat_gunn.h"
#include "liggghts_fixes/fix_gas_pressure_gradient.h"

// The packaged library is built with the default LAMMPS_SMALLBIG integer sizes (its exported
// symbols take `long` for bigint and `int` for tagint, e.g. Domain::unmap(double*, int)).
// Headers compiled with other sizes would silently disagree with the library on class layouts.
static_assert(sizeof(LAMMPS_NS::bigint) == 8 && sizeof(LAMMPS_NS::tagint) == 4 &&
                  sizeof(LAMMPS_NS::imageint) == 4,
              "LIGGGHTS headers must be used with LAMMPS_SMALLBIG, as Debian's library is built");

namespace {

using FixCreatorFn = LAMMPS_NS::Fix* (*)(LAMMPS_NS::LAMMPS*, int, char**);
using FixMap = std::map<std::string, FixCreatorFn>;
using FixMapMember = FixMap* LAMMPS_NS::Modify::*;

// Tag whose only job is to make the friend below findable by ADL.
struct FixMapTag {
  friend FixMapMember fix_map_member(FixMapTag);
};

template <FixMapMember Member>
struct ExposeMember {
  friend FixMapMember fix_map_member(FixMapTag) { return Member; }
};

// The explicit instantiation that is allowed to name the private member.
template struct ExposeMember<&LAMMPS_NS::Modify::fix_map>;

template <class FixStyle>
LAMMPS_NS::Fix* create_fix(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) {
  return new FixStyle(lmp, narg, arg);
}

}  // namespace

void register_cfddem_fix_styles(LAMMPS_NS::LAMMPS* lmp) {
  FixMap& fix_map = *(lmp->modify->*fix_map_member(FixMapTag{}));
  fix_map["gas/field/external"] = &create_fix<cfddem::FixGasField>;
  fix_map["gas/field/prescribed"] = &create_fix<cfddem::FixGasFieldPrescribed>;
  fix_map["gas/drag"] = &create_fix<cfddem::FixGasDrag>;
  fix_map["gas/pressure_gradient"] = &create_fix<cfddem::FixGasPressureGradient>;
  fix_map["gas/heat/gunn"] = &create_fix<cfddem::FixGasHeatGunn>;
}
