// liggghts-ibd: Debian's LIGGGHTS with fix ibd/superquadric registered. Same command line as
// `liggghts` (-in, -var, -log, -echo, -screen, ...): argv goes to LAMMPS_NS::LAMMPS unchanged.
#include <mpi.h>

#include "input.h"
#include "lammps.h"
#include "liggghts/ibd_liggghts.hpp"

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    auto* lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
    ibd::lig::ibd_register_styles(lmp);
    lmp->input->file();
    delete lmp;
    MPI_Finalize();
    return 0;
}
