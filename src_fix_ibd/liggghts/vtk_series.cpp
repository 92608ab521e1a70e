// VtkSeries (vtk_series.hpp).
#include "liggghts/vtk_series.hpp"

#include <fstream>

namespace ibd::lig {

void VtkSeries::configure(const std::string& prefix, int every, MPI_Comm world) {
    prefix_ = prefix;
    every_ = every;
    world_ = world;
    MPI_Comm_rank(world, &me_);
    MPI_Comm_size(world, &nprocs_);
}

std::string VtkSeries::check_prefix() const {
    if (every_ <= 0) return "";
    int ok = 1;
    if (me_ == 0) ok = std::ofstream(prefix_ + ".pvd", std::ios::app) ? 1 : 0;
    MPI_Bcast(&ok, 1, MPI_INT, 0, world_);
    if (ok) return "";
    return "keyword 'vtk_prefix': cannot write '" + prefix_ + ".pvd' (does the directory exist?)";
}

std::string VtkSeries::write(long step, double dt, const std::vector<io::FieldBlock>& blocks) {
    last_step_ = step;
    const std::string ext = blocks.size() == 1 ? ".vts" : ".vtm";
    std::string why;
    int ok = 1, all_ok = 1, nb = static_cast<int>(blocks.size());
    if (!blocks.empty())
        ok = io::write_fields(prefix_ + "_" + std::to_string(step) + "_" + std::to_string(me_) + ext, blocks, why);
    MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, world_);
    if (!all_ok) return "keyword 'vtk_prefix': " + (why.empty() ? "writing failed on a rank" : why);
    std::vector<int> counts(nprocs_);
    MPI_Gather(&nb, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world_);
    if (me_ != 0) return "";
    for (int r = 0; r < nprocs_; ++r)
        if (counts[r]) series_.emplace_back(step, r), blocks_.push_back(counts[r]);
    write_pvd(dt);
    return "";
}

// PREFIX.pvd: every file written so far, by time and rank (rank 0 only).
void VtkSeries::write_pvd(double dt) const {
    std::ofstream pvd(prefix_ + ".pvd");
    pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
    const std::string base = prefix_.substr(prefix_.find_last_of('/') + 1);
    for (std::size_t e = 0; e < series_.size(); ++e)
        pvd << "  <DataSet timestep=\"" << series_[e].first * dt << "\" part=\"" << series_[e].second << "\" file=\""
            << base << "_" << series_[e].first << "_" << series_[e].second << (blocks_[e] == 1 ? ".vts" : ".vtm")
            << "\"/>\n";
    pvd << "</Collection>\n</VTKFile>\n";
}

}  // namespace ibd::lig
