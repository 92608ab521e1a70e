// fix ID group ibd/superquadric ...: heat conduction inside each particle of the group on a
// body-fitted grid (docs/liggghts.md). A thin adapter: the numerics live in the core library
// (ibd::ParticleSolver); this class owns one solver per owned atom, moves it with the atom
// (exchange, sort, restart) and reports per-atom statistics and the group's energy ledger.
#pragma once
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "fix.h"
#include "ibd/solver.hpp"
#include "liggghts/fix_args.hpp"

namespace LAMMPS_NS {

class FixIbdSuperquadric : public Fix {
public:
    FixIbdSuperquadric(class LAMMPS* lmp, int narg, char** arg);
    ~FixIbdSuperquadric() override;
    int setmask() override;
    void init() override;
    void setup(int vflag) override;
    void end_of_step() override;
    void post_run() override;

    double compute_scalar() override;
    double compute_vector(int i) override;

    void grow_arrays(int nmax) override;
    void copy_arrays(int i, int j, int delflag) override;
    int pack_exchange(int i, double* buf) override;
    int unpack_exchange(int nlocal, double* buf) override;
    int pack_restart(int i, double* buf) override;
    void unpack_restart(int nlocal, int nth) override;
    int size_restart(int i) override;
    int maxsize_restart() override;
    void write_restart(FILE* fp) override;
    void restart(char* buf) override;
    double memory_usage() override;

    static constexpr int kColumns = 6;  // f_ID[1..6], see docs/liggghts.md
    static constexpr int kLedger = 6;   // f_ID[1..6] of the global vector

private:
    // Heat that left the group with deleted or lost particles (or arrived with imported ones).
    struct Tally {
        double energy = 0, initial = 0, boundary = 0;
        void add(const ibd::ParticleSolver& s, double sign);
    };

    void fetch_material();
    void fetch_per_type(const char* name, std::vector<double>& dst);
    ibd::Material material_of(int i, const ibd::Shape& shape) const;
    std::unique_ptr<ibd::ParticleSolver> build_solver(int i);
    void create_missing();
    void create_for(int i, double t0);
    std::vector<double> initial_temperatures(int nnew);
    void thermal_step();
    void apply_per_atom_convection();
    void gather_sources();
    void check_finite(const std::vector<long>& bad_cell);
    void rotate_orientations();
    void refresh_stats(int i);
    void fold_tallies();
    void retire(int j);
    void write_vtk();
    int state_doubles() const;
    int pack_state(int i, double* buf) const;
    void unpack_state(int i, const double* buf);
    std::array<double, 4> initial_orientation(int i) const;
    [[noreturn]] void fail(const std::string& msg);

    std::string error_text_;  // the message handed to error->all / error->one
    ibd::lig::FixConfig cfg_;
    ibd::Boundary boundary_;
    std::vector<double> conductivity_, capacity_;  // per atom type (index type - 1)
    class FixPropertyAtom *fix_h_ = nullptr, *fix_tinf_ = nullptr;
    std::vector<std::unique_ptr<ibd::ParticleSolver>> solvers_;
    std::vector<std::array<double, 4>> quat_;
    double** stats_ = nullptr;
    Tally pending_;       // this rank, not yet summed over ranks
    Tally removed_;       // all ranks, summed (identical on every rank)
    int bad_restart_ = 0; // restart records with the wrong length
    bigint last_vtk_step_ = -1;
    std::vector<std::pair<bigint, int>> vtk_series_;  // (step, rank) on rank 0
    std::vector<int> vtk_blocks_;                       // blocks per entry on rank 0
};

}  // namespace LAMMPS_NS
