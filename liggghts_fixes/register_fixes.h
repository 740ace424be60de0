// Makes this project's fix styles known to a LIGGGHTS instance by name.
#pragma once

namespace LAMMPS_NS {
class LAMMPS;
}

// Registers gas/field/external, gas/field/prescribed, gas/drag, gas/pressure_gradient and
// gas/heat/gunn with `lmp`. Call right after `new LAMMPS(...)` and before any input is read.
// A `clear` command in a script rebuilds LIGGGHTS' style tables, so call it again after `clear`.
void register_cfddem_fix_styles(LAMMPS_NS::LAMMPS* lmp);
