// Internal fields of fix ibd/superquadric as VTK (vtk_every, vtk_prefix; docs/liggghts.md):
// PREFIX_STEP_RANK.vts (one particle on the rank) or .vtm per rank and step, all of them listed
// in PREFIX.pvd by rank 0. Collective calls; no LIGGGHTS.
#pragma once
#include <mpi.h>

#include <string>
#include <utility>
#include <vector>

#include "io/vtk_writer.hpp"

namespace ibd::lig {

class VtkSeries {
public:
    void configure(const std::string& prefix, int every, MPI_Comm world);
    // The VTK writer does not report a missing directory, so PREFIX.pvd is probed once per
    // run: "" or why not.
    std::string check_prefix() const;
    // A file is due at this step (and was not written at it yet).
    bool due(long step) const { return every_ > 0 && step % every_ == 0 && step != last_step_; }
    // This rank's blocks at `step` (dt: the time step, for the .pvd's times): "" or why not.
    std::string write(long step, double dt, const std::vector<io::FieldBlock>& blocks);

private:
    void write_pvd(double dt) const;
    std::string prefix_;
    int every_ = 0;
    MPI_Comm world_ = MPI_COMM_NULL;
    int me_ = 0, nprocs_ = 1;
    long last_step_ = -1;
    std::vector<std::pair<long, int>> series_;  // (step, rank) on rank 0
    std::vector<int> blocks_;                   // blocks per entry on rank 0
};

}  // namespace ibd::lig
