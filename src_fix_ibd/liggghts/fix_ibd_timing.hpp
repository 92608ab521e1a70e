// Timing breakdown of fix ibd/superquadric (docs/performance.md, "Where the fix's time goes"):
// wall time of the fix's entry points split into the sections below, printed at the end of
// every run by rank 0 with min / avg / max over ranks, as LIGGGHTS prints its own sections.
#pragma once
#include <cstdio>
#include <string>
#include <vector>

#include <mpi.h>

#include "ibd/phase_timer.hpp"

namespace ibd::lig {

enum FixSection : int {
    kContactSearch,   // touching pairs and walls, contact histories, patches on the grid
    kContactModels,   // the model per pair, patch heat into sources, heat properties
    kBoundaryConds,   // region rules, convection property/atom, Temp set from outside
    kSolve,           // every particle's advance (sweeps, implicit solves, lumped steps)
    kStatistics,      // per-atom columns of the particles that changed
    kCommunication,   // forward communication, ledger and failure reductions
    kOutput,          // VTK fields, the global values thermo reads
    kOther,           // orientations, new and leaving particles, bookkeeping
    kFixSections
};

class FixTiming {
public:
    FixTiming();
    // An entry point of the fix (end_of_step, compute_vector, ...): its wall time is the fix
    // total; time in it outside any named section goes to kOther. Nested entries count once.
    class Entry {
    public:
        explicit Entry(FixTiming& t);
        ~Entry();
        Entry(const Entry&) = delete;
        Entry& operator=(const Entry&) = delete;

    private:
        FixTiming* t_;
    };
    // A section inside an entry point; outside one (setup, restart) it books nothing.
    class Section {
    public:
        Section(FixTiming& t, FixSection s);
        ~Section();
        Section(const Section&) = delete;
        Section& operator=(const Section&) = delete;

    private:
        FixTiming* t_;
        bool on_;
    };
    Entry entry() { return Entry(*this); }
    Section section(FixSection s) { return Section(*this, s); }
    // The same as a Section, for a stretch of statements: begin(s) ... end().
    void begin(FixSection s);
    void end();

    // Collective: the table of this run (since reset) on screen and in the log of rank 0.
    void report(MPI_Comm world, const std::string& fix_id, FILE* screen, FILE* logfile) const;
    void reset();
    double total_seconds() const { return total_; }
    double seconds(FixSection s) const { return timer_.seconds(s); }

private:
    PhaseTimer timer_;
    int depth_ = 0;
    std::vector<bool> open_;  // begin() stack: whether each started a phase
    double total_ = 0;
    PhaseTimer::Clock::time_point entered_{};
};

}  // namespace ibd::lig
