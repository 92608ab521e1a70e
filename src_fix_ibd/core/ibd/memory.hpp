// Memory a run will need, checked before anything is allocated: a run that cannot fit
// stops with a message instead of being killed by the kernel half way (or by an uncaught
// std::bad_alloc). One estimate for the fix, ibd-solo and ibd-bench; what it counts and how
// close it comes to the measured peak resident memory: docs/hardening.md "Memory estimate".
#pragma once
#include <cstddef>
#include <string>

#include "ibd/scheme_id.hpp"

namespace ibd {

// What a run holds at once.
struct MemoryRun {
    int grid = 16;
    std::size_t real_size = sizeof(double);  // field precision
    double particles = 1;                    // particles held at once
    double shapes = 1;       // distinct normalised shapes still to build: one metric and sweep
                             // table each (0: all built already)
    Scheme scheme = Scheme::Euler;
    double threads = 1;      // threads that each keep a scheme's scratch fields
    bool pool = false;       // fields in one ParticlePool (ibd-bench), reserved up front
    // Particle sizes/materials with an implicit scheme: each needs its own linear systems
    // (matrix + ILUT, one per size for every implicit scheme; auto counts one), the cache holds
    // at most 16 per metric.
    double implicit_sizes = 1;
    double extra_bytes = 0;  // what the caller adds (engine buffers it knows of)
};

// Bytes by part. The peak is not their sum: the stable-step operator assembly (once per shape,
// freed before the run) and the run's scratch and implicit systems do not live at once.
struct MemoryEstimate {
    double metric = 0;      // per-shape metric coefficients (double and float copies)
    double sweep = 0;       // per-shape sweep tables of the field precision
    double fields = 0;      // every particle's field and bookkeeping
    double assembly = 0;    // transient: the sparse operator assembled for the stable step
    double scratch = 0;     // integrator scratch fields, per thread
    double implicit = 0;    // implicit systems (matrix, ILUT, build temporaries, Krylov vectors)
    double extra = 0;
    double peak() const;    // bytes the run adds to the process's resident memory at its peak
    std::string describe() const;  // "x GB (metric ..., fields ..., ...)"
};

MemoryEstimate estimate_memory(const MemoryRun& run);

// MemAvailable of /proc/meminfo in bytes (0 when unknown: no check is made then).
std::size_t available_memory_bytes();
// VmRSS / VmHWM of /proc/self/status in bytes (0 when unknown).
std::size_t resident_memory_bytes();
std::size_t peak_resident_memory_bytes();

// "" when `run` fits in what is available (with 10 % headroom), otherwise a message naming
// `what`, what it needs (by part) and what is available.
std::string check_fits(const MemoryRun& run, const std::string& what);

}  // namespace ibd
