// Collective error reports of fix ibd/superquadric: every rank learns the lowest offending atom
// id and the message of the rank that owns it, so that all stop with the same text (LIGGGHTS'
// error->all prints on rank 0). No LIGGGHTS.
#pragma once
#include <mpi.h>

#include <climits>
#include <string>

namespace ibd::lig {

// Lowest atom id over all ranks of the locally offending `local` (0: none here); 0 if none.
inline long lowest_tag(MPI_Comm world, long local) {
    // Ids are > 0: the maximum of -id is the lowest id; LONG_MIN stands for none.
    long key = local ? -local : LONG_MIN, global = LONG_MIN;
    MPI_Allreduce(&key, &global, 1, MPI_LONG, MPI_MAX, world);
    return global == LONG_MIN ? 0 : -global;
}

// The message `mine` of the rank whose `local` is `tag`, on every rank.
inline std::string from_owner(MPI_Comm world, long tag, long local, const std::string& mine) {
    int me = 0, from = -1, root = -1;
    MPI_Comm_rank(world, &me);
    if (tag == local) from = me;
    MPI_Allreduce(&from, &root, 1, MPI_INT, MPI_MAX, world);
    int size = me == root ? static_cast<int>(mine.size()) : 0;
    MPI_Bcast(&size, 1, MPI_INT, root, world);
    std::string text = me == root ? mine : std::string(static_cast<std::size_t>(size), ' ');
    MPI_Bcast(text.data(), size, MPI_CHAR, root, world);
    return text;
}

}  // namespace ibd::lig
