// Error estimate of one thermal step of one particle (docs/accuracy.md, "The estimate inside the
// fix"), computed on copies: the particle itself is never changed.
//
//  time: step doubling. The step the run takes (dt, with the sub-steps n the scheme needs) against
//        2n sub-steps of dt / 2n from the same state; with the scheme's order p the error of the
//        step taken is rms |T_dt - T_dt/2| 2^p / (2^p - 1) (Richardson).
//  grid: the same step on a grid of twice the cells per direction (GridCopy::Finer, the default:
//        field prolonged by triquadratic interpolation in computational coordinates, the same
//        boundary conditions, point sources split over the child cells by volume); the fine
//        increment restricted by volume, and the error of the step taken is
//        rms |R dT_2N - dT_N| 2^2 / (2^2 - 1) (nominal spatial order 2, docs/method.md section 2).
//        GridCopy::Half: the same step on half the cells per direction (field restricted by
//        volume, sources in the parent cell), rms |R T_N - T_N/2| / (2^2 - 1); it is kept for
//        comparison (docs/accuracy.md: grids 4 and 6 are too far from the asymptotic range).
// rms: the root mean square over the particle's volume (cells weighted by their volume).
// Both are local: the error this one step adds, in kelvin, not the error accumulated since t = 0.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ibd/solver.hpp"

namespace ibd {

struct StepErrors {
    double time_K = 0;
    double grid_K = 0;
    std::string scheme;  // the scheme of the step (auto: the one it chose)
    bool ok = true;      // false: a copy's advance failed (message)
    std::string message;
};

// Nominal time order of a scheme of the table (auto resolved first); 0 for auto.
int scheme_time_order(Scheme scheme);

// Which copy carries the grid estimate.
enum class GridCopy { Finer, Half };

// Grids error_estimate accepts: Metric needs 4 cells per direction, and the finer copy (2 grid
// per direction) must stay within the fix's largest grid, 1024 (the kernels index cells with int).
constexpr int kMinEstimateGrid = 4;
constexpr int kMaxEstimateGrid = 512;
// Why `grid` cannot carry a grid estimate ("" when it can).
std::string estimate_grid_problem(int grid);

// The estimate of the step advance(dt, scheme) would take now. `solver` must be resolved
// (plan() == Resolved) and on a grid estimate_grid_problem accepts.
StepErrors estimate_step_errors(const ParticleSolver& solver, double dt, Scheme scheme,
                                GridCopy grid_copy = GridCopy::Finer);

// A copy on the same grid (field, ledger, sources, generation); always resolved (no skip/lumping).
std::unique_ptr<ParticleSolver> copy_solver(const ParticleSolver& solver);
// The same particle on the grid of half the cells per direction: restricted field, the same
// patch rules and values, point sources in the parent cells.
std::unique_ptr<ParticleSolver> coarse_copy(const ParticleSolver& solver);
// The same particle on the grid of twice the cells per direction: prolonged field, the same
// patch rules and values, each point source split over its 8 child cells by volume.
std::unique_ptr<ParticleSolver> fine_copy(const ParticleSolver& solver);
// Triquadratic (Lagrange, 3 x 3 x 3 cells) interpolation in computational coordinates of a field
// on grid n >= 4 to the cell centres of grid 2n (one-sided stencils at the grid's ends).
std::vector<double> prolong_field(int n, const std::vector<double>& field);
// Volume-weighted average of each 2x2x2 block of a field on `fine` (even n).
// Volume of each 2x2x2 block of cells of `fine` (the parent cells on grid n / 2).
std::vector<double> parent_volumes(const Metric& fine);
std::vector<double> restrict_field(const Metric& fine, const std::vector<double>& field);
std::vector<double> field_of(const ParticleSolver& solver);

// The sample: `count` of the candidate atom tags, in a fixed pseudo-random order of the tag
// (splitmix64), so that the choice is spread over the bed and the same on any rank count.
std::uint64_t sample_rank(long tag);
std::vector<long> choose_sample(std::vector<long> candidate_tags, int count);

struct TaggedErrors {
    long tag = 0;
    double time_K = 0, grid_K = 0;
};
struct SampleSummary {
    int count = 0;
    double time_max = 0, time_mean = 0, grid_max = 0, grid_mean = 0;
};
// Max and mean over the sample, summed in tag order (the same bits on any rank count).
SampleSummary summarise(std::vector<TaggedErrors> errors);

}  // namespace ibd
