// error_estimate every N [sample S] of fix ibd/superquadric (docs/accuracy.md, "The estimate
// inside the fix"): every N thermal steps, before the step advances, the time and grid error of
// that step for a sample of S resolved particles, on copies (ibd/error_estimate.hpp). The sample
// and the reduction go by atom tag, so every rank count gives the same numbers, bit for bit.
#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "atom.h"
#include "comm.h"
#include "update.h"
#include "liggghts/fix_ibd_superquadric.h"

using namespace LAMMPS_NS;

namespace {

// Every rank's values, in rank order (the callers sort them by tag afterwards).
template <class T>
std::vector<T> gather_all(const std::vector<T>& mine, MPI_Datatype type, MPI_Comm world, int nprocs) {
    int count = static_cast<int>(mine.size());
    std::vector<int> counts(nprocs), offsets(nprocs, 0);
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
    for (int r = 1; r < nprocs; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
    std::vector<T> all(static_cast<std::size_t>(offsets.back() + counts.back()));
    MPI_Allgatherv(mine.data(), count, type, all.data(), counts.data(), offsets.data(), type, world);
    return all;
}

}  // namespace

namespace {
// Adds the time of a scope to a counter (the estimate's cost, in the log line).
struct WallClock {
    double& total;
    double start = MPI_Wtime();
    ~WallClock() { total += MPI_Wtime() - start; }
};
}  // namespace

void FixIbdSuperquadric::estimate_errors(double dt) {
    if (cfg_.estimate_every <= 0 || (update->ntimestep / cfg_.every) % cfg_.estimate_every != 0) return;
    const WallClock clock{estimate_wall_s_};
    const int n = atom->nlocal;
    auto resolved = [&](int i) {
        return solvers_[i] && solvers_[i]->plan() == ibd::ParticleSolver::StepPlan::Resolved;
    };
    // The sample: each rank's first S candidates, pooled, the first S of those (ibd::choose_sample).
    std::vector<long> mine;
    for (int i = 0; i < n; ++i)
        if (resolved(i)) mine.push_back(static_cast<long>(atom->tag[i]));
    mine = ibd::choose_sample(mine, cfg_.estimate_sample);
    const std::vector<long> sample =
        ibd::choose_sample(gather_all(mine, MPI_LONG, world, comm->nprocs), cfg_.estimate_sample);

    std::vector<int> members;
    for (int i = 0; i < n; ++i)
        if (resolved(i) && std::binary_search(sample.begin(), sample.end(), static_cast<long>(atom->tag[i])))
            members.push_back(i);
    const int m = static_cast<int>(members.size());
    std::vector<double> local(3 * static_cast<std::size_t>(m));  // tag, time K, grid K
    std::vector<char> ok(m, 1);
#pragma omp parallel for schedule(dynamic, 1) if (m > 1)
    for (int k = 0; k < m; ++k) {
        const int i = members[k];
        local[3 * k] = static_cast<double>(atom->tag[i]);
        try {
            const ibd::StepErrors e = ibd::estimate_step_errors(*solvers_[i], dt, cfg_.scheme_id);
            ok[k] = e.ok;
            local[3 * k + 1] = e.time_K;
            local[3 * k + 2] = e.grid_K;
        } catch (const std::exception&) {
            ok[k] = 0;  // a copy that cannot be stepped leaves the real particle as it is
        }
    }
    std::vector<double> kept;
    for (int k = 0; k < m; ++k)
        if (ok[k]) kept.insert(kept.end(), local.begin() + 3 * k, local.begin() + 3 * k + 3);
    const std::vector<double> all = gather_all(kept, MPI_DOUBLE, world, comm->nprocs);
    std::vector<ibd::TaggedErrors> errors;
    for (std::size_t k = 0; k + 2 < all.size(); k += 3)
        errors.push_back({static_cast<long>(all[k]), all[k + 1], all[k + 2]});
    estimate_failed_ += static_cast<long>(sample.size()) - static_cast<long>(errors.size());
    estimate_last_ = ibd::summarise(std::move(errors));
    if (estimate_last_.count == 0) return;
    ++estimate_count_;
    estimate_worst_time_ = std::max(estimate_worst_time_, estimate_last_.time_max);
    estimate_worst_grid_ = std::max(estimate_worst_grid_, estimate_last_.grid_max);
}

double FixIbdSuperquadric::estimate_entry(int k) const {
    switch (k) {
        case 0: return estimate_last_.time_max;
        case 1: return estimate_last_.time_mean;
        case 2: return estimate_last_.grid_max;
        default: return estimate_last_.grid_mean;
    }
}

void FixIbdSuperquadric::report_estimates() {
    if (cfg_.estimate_every <= 0) return;
    double wall = 0;  // the slowest rank's time in the estimates
    MPI_Reduce(&estimate_wall_s_, &wall, 1, MPI_DOUBLE, MPI_MAX, 0, world);
    if (comm->me == 0) print_estimates(wall);
    estimate_worst_time_ = estimate_worst_grid_ = estimate_wall_s_ = 0;
    estimate_count_ = estimate_failed_ = 0;
}

void FixIbdSuperquadric::print_estimates(double wall) const {
    char line[640];
    std::snprintf(line, sizeof line,
                  "fix ibd/superquadric error_estimate (every %d thermal steps, sample %d): %ld estimates"
                  "%s; per thermal step, largest in the run: time %.3e K, grid %.3e K; last (max / mean over"
                  " %d particles): time %.3e / %.3e K, grid %.3e / %.3e K; %.3g s in the estimates\n",
                  cfg_.estimate_every, cfg_.estimate_sample, estimate_count_,
                  estimate_failed_ ? (", " + std::to_string(estimate_failed_) + " copies could not be stepped").c_str() : "",
                  estimate_worst_time_, estimate_worst_grid_, estimate_last_.count, estimate_last_.time_max,
                  estimate_last_.time_mean, estimate_last_.grid_max, estimate_last_.grid_mean, wall);
    if (screen) std::fputs(line, screen);
    if (logfile) std::fputs(line, logfile);
}
