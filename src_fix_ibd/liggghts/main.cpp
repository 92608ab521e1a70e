// liggghts-ibd: Debian's LIGGGHTS with fix ibd/superquadric registered. Same command line as
// `liggghts` (-in, -var, -log, -echo, -screen, ...): argv goes to LAMMPS_NS::LAMMPS unchanged.
#include <mpi.h>

#include <cstdio>
#include <new>

#include "input.h"
#include "lammps.h"
#include "liggghts/ibd_liggghts.hpp"

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    auto* lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
    ibd::lig::ibd_register_styles(lmp);
    try {
        lmp->input->file();
    } catch (const std::bad_alloc&) {  // memory gone after the fix's estimate said it fits
        std::fprintf(stderr, "ERROR: liggghts-ibd: out of memory (std::bad_alloc)\n");
        std::fflush(stderr);
        MPI_Abort(MPI_COMM_WORLD, 4);
    }
    delete lmp;
    MPI_Finalize();
    return 0;
}
