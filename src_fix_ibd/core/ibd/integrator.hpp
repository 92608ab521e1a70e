// Time integrators behind one table (docs/method.md section 5): adding a scheme touches integrators.cpp.
#pragma once
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "ibd/operator.hpp"
#include "ibd/scheme_id.hpp"
#include "ibd/solver.hpp"

namespace ibd {

template <class Real> class SweepTable;  // sweep.hpp

// Everything a scheme needs to advance one particle's field in place.
template <class Real> struct Stepper {
    OperatorView<Real> op;
    Real* t = nullptr;            // the field, advanced in place
    std::size_t cells = 0;
    const Real* inv_vol = nullptr;  // 1 / unit-shape cell volume
    double inv_mass_scale = 0;      // 1 / (rho c_p L^3)
    const std::vector<PointSource>* sources = nullptr;
    Ledger* ledger = nullptr;
    // Heat generated inside (generation.hpp), inactive by default; cell c has the volume
    // volume_scale / inv_vol[c] (volume_scale = L^3).
    GenerationCoefficients generation;
    double volume_scale = 0;
    // Step limit of a T-dependent source (source_step_limit at the field the advance starts
    // from); every scheme sub-steps below it. Infinite without one.
    double dt_source = std::numeric_limits<double>::infinity();
    double dt_stable = 0;    // forward Euler limit 2 / Gershgorin rate, s
    double dt_positive = 0;  // limit below which explicit updates are convex combinations, s
    bool parallel = false;   // OpenMP inside one particle (ibd-solo); off inside the fix
    // The metric's fused-sweep table (sweep.hpp); when set and not `parallel`, euler sub-steps
    // use the fused in-place sweep (the same numbers as residual() + update, faster).
    std::shared_ptr<const SweepTable<Real>> sweep;
    long max_sweeps = kDefaultMaxSweeps;
    // Set by the table's guard (integrators.cpp) for the advance in progress: the scheme's name
    // and the envelope [allowed_lo, allowed_hi] the field must stay inside (the data range
    // widened by the scheme's documented excursion); check_finite stops a scheme leaving it.
    const char* scheme = "";
    double allowed_lo = -std::numeric_limits<double>::infinity();
    double allowed_hi = std::numeric_limits<double>::infinity();

    // r = heat gained per cell, W, point sources and generated heat included.
    void residual(const Real* field, Real* r) const;
    // out = dT/dt.
    void rate(const Real* field, Real* out) const;
    // Heat entering through boundary and sources, W.
    double heat_in_rate(const Real* field) const;
    double source_rate() const;
    // Heat generated inside at `field`, W (0 without generation).
    double generated_rate(const Real* field) const;
    bool generates() const { return generation.active(); }
    // Thread-local scratch array number `slot` (cells long), reused across particles.
    Real* scratch(int slot) const;
    Real* gradient_scratch() const;  // 3 cells, used by residual()
};

template <class Real> using AdvanceFn = AdvanceResult (*)(Stepper<Real>&, double dt);

struct SchemeEntry {
    Scheme id;
    const char* name;
    const char* summary;
    AdvanceFn<double> run_double;  // guarded: range, ledger and sweep-count checks included
    AdvanceFn<float> run_float;
    // Documented excursion (docs/integrators.md, "Boundedness"): how far outside the range of its
    // data (initial field, boundary values, source heating) the scheme may legitimately go, as a
    // fraction of that range. Beyond it the advance stops with ok = false: divergence.
    double excursion;
    // Stiff modes flip sign from step to step (amplification -> -1): Crank-Nicolson. A cell
    // driven by a held heat rate then swings; the fix's contact exchange bound allows for the
    // swing the patch temperature reads (probe_gain, contact.hpp).
    bool rings = false;
};

const std::vector<SchemeEntry>& scheme_table();
const SchemeEntry* find_scheme(const std::string& name);  // null for an unknown name
const SchemeEntry& scheme_entry(Scheme scheme);

// Index of the first non-finite value, or -1.
template <class Real> long first_non_finite(const Real* t, std::size_t cells);

}  // namespace ibd
