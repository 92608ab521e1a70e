// Style registration for LIGGGHTS 3.8, which has no plugin loader.
#pragma once

namespace LAMMPS_NS {
class LAMMPS;
}

namespace ibd::lig {

// Adds `fix ibd/superquadric` to the fix styles of `lmp`. Call it after constructing the
// LAMMPS instance and before reading any input (lmp->input->file()). Safe to call twice.
void ibd_register_styles(LAMMPS_NS::LAMMPS* lmp);

}  // namespace ibd::lig

// The same function at global scope, for C++ callers that embed LIGGGHTS themselves.
void ibd_register_styles(LAMMPS_NS::LAMMPS* lmp);
