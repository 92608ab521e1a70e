// fix ID group ibd/superquadric ...: heat conduction inside each particle of the group on a
// body-fitted grid (docs/liggghts.md). A thin adapter: the numerics live in the core library
// (ibd::ParticleSolver); this class parses, checks, schedules and packs: it owns one solver per
// owned atom (a view of a slot in the fix's pools, ibd::PoolRegistry), moves it with the atom
// (exchange, sort, restart) and reports per-atom statistics and the group's energy ledger.
// Contact exchange, the hosts' thermal bodies, the walls, the ledger totals, region boundaries
// and the VTK series are modules of their own (docs/liggghts.md, "Layout of the adapter").
// With contact_model, touching particles (and wall_temperature walls) exchange heat through
// the core contact models, conservatively and independent of the decomposition (docs/contacts.md).
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fix.h"
#include "ibd/contact.hpp"
#include "ibd/error_estimate.hpp"
#include "ibd/pool.hpp"
#include "ibd/solver.hpp"
#include "liggghts/contact_exchange.hpp"
#include "liggghts/contact_pairs.hpp"
#include "liggghts/fix_args.hpp"
#include "liggghts/fix_ibd_timing.hpp"
#include "liggghts/ledger_totals.hpp"
#include "liggghts/region_boundaries.hpp"
#include "liggghts/thermal_bodies.hpp"
#include "liggghts/thermal_walls.hpp"
#include "liggghts/vtk_series.hpp"


namespace LAMMPS_NS {

class FixIbdSuperquadric : public Fix {
public:
    FixIbdSuperquadric(class LAMMPS* lmp, int narg, char** arg);
    ~FixIbdSuperquadric() override;
    int setmask() override;
    void post_create() override;
    void init() override;
    void init_list(int id, class NeighList* list) override;
    void setup(int vflag) override;
    void end_of_step() override;
    void post_run() override;
    void pre_delete(bool unfixflag) override;

    double compute_scalar() override;
    double compute_vector(int i) override;

    void grow_arrays(int nmax) override;
    void copy_arrays(int i, int j, int delflag) override;
    int pack_exchange(int i, double* buf) override;
    int unpack_exchange(int nlocal, double* buf) override;
    int pack_comm(int n, int* list, double* buf, int pbc_flag, int* pbc) override;
    void unpack_comm(int n, int first, double* buf) override;
    int pack_restart(int i, double* buf) override;
    void unpack_restart(int nlocal, int nth) override;
    int size_restart(int i) override;
    int maxsize_restart() override;
    void write_restart(FILE* fp) override;
    void restart(char* buf) override;
    double memory_usage() override;

    static constexpr int kColumns = 6;  // f_ID[1..6], see docs/liggghts.md
    // The global vector (ledger_totals.hpp): f_ID[1..6] the energy ledger; [7..10] particles
    // resolved / skipped / lumped at the last thermal step (all ranks), resident bytes per
    // particle (docs/performance.md); [11] stored heat changed by `set ... property/atom Temp`
    // (docs/liggghts.md); parts of f_ID[2]: [12] heat generated inside the particles
    // (`heatSource` and `heat_generation`), [13] from `convectiveHeatFlux`, [14 + w] in through
    // the w-th fix wall/gran of the deck.
    static constexpr int kLedger = ibd::lig::kLedgerEntries;
    static constexpr int kVector = ibd::lig::kVectorEntries;
    static constexpr int kSetJ = ibd::lig::kSetJ, kGeneratedJ = ibd::lig::kGeneratedJ,
                         kConvectiveJ = ibd::lig::kConvectiveJ, kBooked = ibd::lig::kBooked;
    // Contacts (docs/contacts.md; contact_exchange.hpp): at most kMaxContacts per particle; each
    // side's slots travel to ghosts by forward communication.
    static constexpr int kMaxContacts = ibd::lig::kMaxContacts;
    static constexpr int kSlotColumns = ibd::lig::ContactSlots::kColumns;  // count, slots
    static constexpr int kContactBlock = ibd::lig::kContactBlock;          // count, records

private:
    using Tally = ibd::lig::Tally;
    using Contact = ibd::lig::Contact;
    using Partner = ibd::lig::Partner;

    void fetch_material();
    void fetch_per_type(const char* name, std::vector<double>& dst);
    ibd::Material material_of(int i, const ibd::Shape& shape) const;
    std::unique_ptr<ibd::ParticleSolver> build_solver(int i);
    void create_missing();
    void check_memory(int count);
    void create_for(int i, double t0);
    std::vector<double> initial_temperatures();
    void thermal_step();
    // Boundary of a particle: the rules that hold for it (region_boundaries.hpp).
    void resolve_regions();
    void apply_boundaries();
    void gather_sources();
    // Contact heat, three phases per thermal step: each owner finds its touching partners and
    // fills its slots, ghosts receive them, each owner evaluates its pairs (side 1 = lower tag).
    // Touching partners of one owned atom: (partner, atom index; a mesh hit's index for a triangle).
    using Touching = ibd::lig::ContactExchange::Touching;
    void find_contacts(double now, double dt);
    std::vector<Touching> touching_pairs();
    double contact_geometry(int i, Partner partner, int j, ibd::lig::Offset& offset) const;
    // area_correction (fix_ibd_area_correction.cpp): overlap factor per pair of atom types (wall types too).
    void resolve_area_correction();
    // heat/gran's per-atom properties (fix_ibd_properties.cpp, docs/liggghts.md).
    void adopt_properties();
    void find_properties();
    void apply_external_temperatures();
    void add_property_sources(int i, std::vector<ibd::PointSource>& sources, double dt);
    // heat_generation TYPE total v_name: the variables checked (init) and evaluated once per
    // thermal step into variable_source_W_ (per owned atom, W).
    void check_generation_variables();
    void evaluate_generation_variables();
    bool has_property_sources() const;
    void write_properties(int i);
    bool temperature_was_set(int i) const;
    double initial_temperature_of(int i, double t0);
    void evaluate_contacts(double dt);
    int contact_doubles() const { return model_ ? kContactBlock : 0; }
    void check_finite(const std::vector<long>& bad_cell);
    void check_runaway();
    void create_engine();
    template <class Real>
    void advance_on_engine(ibd::PoolEngine<Real>& engine, double dt, std::vector<long>& bad_cell);
    std::vector<double> generated_heat() const;                 // Ledger::generated_J per atom
    void book_generated_heat(const std::vector<double>& before);  // into f_ID[12]
    void rotate_orientations();
    // The global vector, summed over ranks once per step and state (ledger_totals.hpp).
    const std::vector<double>& global_vector();
    void refresh_stats(int i);
    void fold_tallies();
    void retire(int j);
    void write_vtk();
    int state_doubles() const;
    int pack_state(int i, double* buf) const;
    // room: doubles readable at buf (restart); 0 for a record from another rank (exchange).
    void unpack_state(int i, const double* buf, long room = 0);
    [[noreturn]] void fail(const std::string& msg);
    // Before solvers are made: every new group atom has a body and material values for its type.
    void check_new_atoms();
    // The hosts' thermal bodies (thermal_bodies.hpp): spheres with `shape`, or atom_style
    // superquadric's own; chosen once, when the fix is made.
    std::unique_ptr<ibd::lig::ThermalBodies> bodies_;

    std::string error_text_;  // the message handed to error->all / error->one
    ibd::lig::FixConfig cfg_;
    ibd::lig::RegionBoundaries regions_;  // boundary rules bound to regions, a Boundary per combination
    std::vector<double> conductivity_, capacity_;  // per atom type (index type - 1)
    class FixPropertyAtom *fix_h_ = nullptr, *fix_tinf_ = nullptr;
    // The particles' state lives in these pools; solvers_ are views of their slots.
    ibd::MetricCache metrics_;  // this fix's metrics; the tables derived from each live in it
    std::shared_ptr<ibd::PoolRegistry> pools_ = std::make_shared<ibd::PoolRegistry>();
    std::vector<std::unique_ptr<ibd::ParticleSolver>> solvers_;
    std::vector<ibd::Quaternion> quat_;
    double** stats_ = nullptr;
    Tally pending_;       // this rank, not yet summed over ranks
    Tally removed_;       // all ranks, summed (identical on every rank)
    ibd::lig::LedgerCache ledger_;  // the last global vector (invalidated by any change of state)
    // The lowest atom id on this rank whose restart record failed its check (0: none), and why.
    long bad_restart_atom_ = 0;
    std::string bad_restart_why_;
    std::unique_ptr<ibd::ContactModel> model_;      // null for contact_model none
    // backend opencl: the pool engine (per precision); null for backend cpu.
    std::unique_ptr<ibd::PoolEngine<double>> engine_double_;
    std::unique_ptr<ibd::PoolEngine<float>> engine_float_;
    class NeighList* list_ = nullptr;                // full list of the fix (contacts only)
    ibd::lig::ContactExchange exchange_;             // contacts, patches and slots per atom
    ibd::lig::ThermalWalls walls_;  // every fix wall/gran before this fix, and this step's mesh hits
    std::vector<double> wall_J_;                   // this rank's heat in through each wall (J)
    std::array<double, kBooked> booked_J_{};       // this rank's f_ID[11..13] (J)
    ibd::lig::AreaRule area_rule_;                 // contact_area and area_correction
    // Temp, heatFlux (kept current), heatSource, convectiveHeatFlux (read when they exist).
    class FixPropertyAtom *fix_temp_ = nullptr, *fix_heat_flux_ = nullptr;
    class FixPropertyAtom *fix_heat_source_ = nullptr, *fix_convective_ = nullptr;
    std::vector<double> variable_source_W_;  // this thermal step's heat_generation total, W
    bool temp_adopted_ = false;   // the deck defined Temp: its values are initial temperatures
    double temp_default_ = 0;     // default value of the Temp this fix created
    bool temp_synced_ = false;    // a setup ran since post_create (Temp then holds our values)
    ibd::lig::VtkSeries vtk_;  // vtk_every / vtk_prefix
    // Last thermal step on this rank: particles resolved, skipped, lumped (StepEconomy).
    ibd::lig::PlanCounts plan_counts_;  // this thermal step's, by ibd::StepPlan: f_ID[7..9]
    std::vector<char> restat_;  // per local atom: stats must be refreshed after this thermal step
    void count_plan(const ibd::AdvanceResult& r, int i);
    ibd::lig::FixTiming timing_;  // the run's timing breakdown, printed by post_run
    // This run's traffic of a pool engine (backend opencl), reported by post_run.
    struct EngineTraffic {
        double bytes = 0, field_bytes = 0;
        double table_bytes = 0;  // of `bytes`, the engine's tables (PoolAdvanceReport::bytes_tables)
        long thermal_steps = 0;
        double fetched_seen = 0;   // PoolRegistry::fetched_bytes() already counted
        double fetched_bytes = 0;  // of `bytes`, fields the host read back from the device
    } engine_traffic_;
    void count_fetched_bytes();
    void report_engine_traffic();
    // This run's contact evaluations and those the exchange bound limited, reported by post_run
    // when any was.
    ibd::lig::ContactBound contact_bound_;
    void report_contact_bound();
    bool scheme_rings_ = false;  // the scheme's stiff modes flip sign (SchemeEntry::rings: CN)
    // error_estimate (fix_ibd_error_estimate.cpp; docs/accuracy.md): f_ID[14 + walls ...] are
    // the last estimate's time max / mean and grid max / mean (K), after the wall entries.
    static constexpr int kEstimateEntries = 4;
    int estimate_entries() const { return cfg_.estimate_every > 0 ? kEstimateEntries : 0; }
    int first_estimate_entry() const { return kVector + kBooked + static_cast<int>(walls_.size()); }
    void estimate_errors(double dt);  // before the step advances, on copies of the sample
    double estimate_entry(int k) const;
    void report_estimates();  // the log line at the end of a run; the run's tallies restart
    void print_estimates(double wall_s) const;
    ibd::SampleSummary estimate_last_;
    // This run (since the last post_run): largest estimates, counts, this rank's time in them.
    double estimate_worst_time_ = 0, estimate_worst_grid_ = 0;
    long estimate_count_ = 0, estimate_failed_ = 0;
    double estimate_wall_s_ = 0;
};

}  // namespace LAMMPS_NS
