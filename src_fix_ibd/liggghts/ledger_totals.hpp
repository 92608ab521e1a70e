// The global vector of fix ibd/superquadric (docs/liggghts.md, "Outputs"), without LIGGGHTS or
// MPI: each rank gathers its terms in one vector (LedgerTerms), the fix sums them over ranks in
// one reduction, and global_vector() turns the sums into f_ID[1 .. 13 + walls]. LedgerCache keeps
// the result until the step or the fix's state changes, so a thermo line asking for every entry
// costs one pass over the particles and one reduction.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "ibd/solver.hpp"

namespace ibd::lig {

// Heat that left the group with deleted or lost particles (or arrived with imported ones).
struct Tally {
    double energy = 0, initial = 0, boundary = 0;
    void add(const ParticleSolver& s, double sign) {
        const Ledger& l = s.ledger();
        energy += sign * s.energy();
        initial += sign * l.initial_J;
        boundary += sign * l.heat_in();
    }
};

// Particles of the last thermal step by plan, indexed by ibd::StepPlan (f_ID[7..9]: resolved,
// skipped, lumped, the enum's order).
class PlanCounts {
public:
    static constexpr int kPlans = 3;
    void clear() { n_.fill(0); }
    void add(StepPlan p) { ++n_[static_cast<int>(p)]; }
    long& operator[](int plan) { return n_[plan]; }  // plan: static_cast<int>(StepPlan)
    long operator[](StepPlan p) const { return n_[static_cast<int>(p)]; }

private:
    std::array<long, kPlans> n_{};
};
static_assert(static_cast<int>(StepPlan::Resolved) == 0 && static_cast<int>(StepPlan::Skip) == 1 &&
                  static_cast<int>(StepPlan::Lumped) == 2,
              "f_ID[7..9] follow StepPlan's order");

// Heat booked outside the particles' ledgers (f_ID[11..13], J).
enum Booked { kSetJ, kGeneratedJ, kConvectiveJ, kBooked };

// f_ID[1..6]: the energy ledger; [7..9] plans; [10] resident bytes per particle; [11..13] booked;
// [14 + w] heat in through wall w.
constexpr int kLedgerEntries = 6;
constexpr int kVectorEntries = kLedgerEntries + PlanCounts::kPlans + 1;

// One rank's terms of the global vector, in the layout of one reduction (MPI_SUM).
class LedgerTerms {
public:
    enum Term { kStored, kInitial, kBoundary, kRemoved, kBytes, kParticles, kPlan0, kBooked0 = kPlan0 + PlanCounts::kPlans,
                kWall0 = kBooked0 + kBooked };
    explicit LedgerTerms(int walls) : v_(kWall0 + walls, 0.0) {}
    void add_particle(const ParticleSolver& s) {
        v_[kStored] += s.energy();
        v_[kInitial] += s.ledger().initial_J;
        v_[kBoundary] += s.ledger().heat_in();
        v_[kBytes] += static_cast<double>(s.bytes());
        v_[kParticles] += 1;
    }
    // After the particles: those that left this rank and are not yet summed (pending).
    void add_pending(const Tally& pending) {
        v_[kRemoved] = pending.energy;
        v_[kInitial] += pending.initial;
        v_[kBoundary] += pending.boundary;
    }
    void set_plans(const PlanCounts& p) {
        for (int k = 0; k < PlanCounts::kPlans; ++k) v_[kPlan0 + k] = static_cast<double>(p[static_cast<StepPlan>(k)]);
    }
    void set_booked(const std::array<double, kBooked>& b) { std::copy(b.begin(), b.end(), v_.begin() + kBooked0); }
    void set_walls(const std::vector<double>& w) { std::copy(w.begin(), w.end(), v_.begin() + kWall0); }
    std::vector<double>& data() { return v_; }

private:
    std::vector<double> v_;
};

// f_ID[1 .. kVectorEntries + kBooked + walls] from the terms summed over ranks and the particles
// removed so far (all ranks). stored = inserted + boundary + set - removed, to round-off.
inline std::vector<double> global_vector(const std::vector<double>& sum, const Tally& removed_before) {
    using T = LedgerTerms;
    // The resets of `set` change stored heat without passing the surface: an entry of their own.
    const double stored = sum[T::kStored], inserted = sum[T::kInitial] + removed_before.initial;
    const double reset = sum[T::kBooked0 + kSetJ];
    const double boundary = sum[T::kBoundary] + removed_before.boundary;
    const double removed = sum[T::kRemoved] + removed_before.energy;
    const double imbalance = stored - inserted - boundary - reset + removed;
    const double scale = std::max({std::fabs(stored), std::fabs(inserted), std::fabs(boundary), std::fabs(reset),
                                   std::fabs(removed), 1e-300});
    std::vector<double> v = {stored, boundary, removed, imbalance, inserted, imbalance / scale};
    for (int k = 0; k < PlanCounts::kPlans; ++k) v.push_back(sum[T::kPlan0 + k]);
    v.push_back(sum[T::kParticles] > 0 ? sum[T::kBytes] / sum[T::kParticles] : 0.0);
    v.insert(v.end(), sum.begin() + T::kBooked0, sum.end());  // booked, then walls
    return v;
}

// The ledger's global restart record (the same on every rank): count (this entry included),
// removed (energy, initial, boundary), then `booked` (f_ID[11..13] and one entry per wall,
// summed over ranks).
inline std::vector<double> ledger_record(const Tally& removed, const std::vector<double>& booked) {
    std::vector<double> list = {0.0, removed.energy, removed.initial, removed.boundary};
    list.insert(list.end(), booked.begin(), booked.end());
    list[0] = static_cast<double>(list.size());
    return list;
}

// Reads a ledger_record for `walls` walls: "" or why it cannot be used.
inline std::string read_ledger_record(const char* buf, int walls, Tally& removed, std::vector<double>& booked) {
    double count = 0;
    std::memcpy(&count, buf, sizeof(double));
    const double expected = 4.0 + kBooked + static_cast<double>(walls);
    if (count != expected)
        return "restart file: the global ledger record has " + std::to_string(count) + " entries, this deck needs " +
               std::to_string(static_cast<long>(expected)) +
               " (the walls before the fix changed, or the file is damaged)";
    std::vector<double> list(static_cast<std::size_t>(expected));
    std::memcpy(list.data(), buf, list.size() * sizeof(double));
    for (double v : list)
        if (!std::isfinite(v)) return "restart file: the global ledger record is not finite (damaged file)";
    removed = {list[1], list[2], list[3]};
    booked.assign(list.begin() + 4, list.end());
    return "";
}

// The last global vector, valid for one step until invalidated (a change of the particles,
// their fields or the tallies on any rank: the fix agrees on staleness collectively).
class LedgerCache {
public:
    bool fresh(long step) const { return valid_ && step == step_; }
    void keep(long step, std::vector<double> v) { step_ = step, values_ = std::move(v), valid_ = true; }
    void invalidate() { valid_ = false; }
    const std::vector<double>& values() const { return values_; }

private:
    bool valid_ = false;
    long step_ = -1;
    std::vector<double> values_;
};

}  // namespace ibd::lig
