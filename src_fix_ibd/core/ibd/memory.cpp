#include "ibd/memory.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace ibd {

namespace {

// Sizes of the containers each part allocates (ibd/metric.hpp, ibd/sweep.hpp, operator.cpp
// assemble, implicit.cpp build_system); n is the grid, c = n^3 cells.
struct GridCounts {
    double n, c, block, bfaces, nnz, interior;
    explicit GridCounts(int grid) : n(grid) {
        c = n * n * n;
        block = (n + 1) * n * n;  // faces of one direction
        bfaces = 6 * n * n;
        // Entries of the 19-point operator: each offset with k nonzero components reaches
        // n^(3-k) (n-1)^k cells.
        nnz = c + 6 * n * n * (n - 1) + 12 * n * (n - 1) * (n - 1);
        interior = std::max(n - 2, 0.0) * std::max(n - 2, 0.0) * std::max(n - 2, 0.0);
    }
};

// Metric: 9 face coefficients per face (double + float), boundary areas (double + float),
// boundary face centres (3 doubles) and cells (uint32), volume (double), 1/volume (both).
double metric_bytes(const GridCounts& g) {
    return 9 * g.block * 12 + g.bfaces * (12 + 24 + 4) + g.c * (8 + 12);
}

// Sweep table: per x-plane 6 n^2 + 3 (n+1) n coefficients, plus 1/volume.
double sweep_bytes(const GridCounts& g, double real) {
    return (g.n * (6 * g.n * g.n + 3 * (g.n + 1) * g.n) + g.c) * real;
}

// assemble(): one std::vector<pair<int,double>> per row while the columns are gathered (an
// interior row holds 19 entries in a capacity of 32: a 528-byte heap chunk; rows at the
// boundary at most 16 in 272 bytes), then the CSR arrays (int column + double value per entry,
// row pointers) and the unit, gradient and affine fields.
double assembly_bytes(const GridCounts& g) {
    const double rows = 24 * g.c + 528 * g.interior + 272 * (g.c - g.interior);
    return rows + 12 * g.nnz + g.c * (4 + 8 + 24 + 8);
}

// Scratch fields of `cells` reals a thread keeps for the scheme (ibd/stepper.cpp slots plus the
// gradient scratch of 3 fields).
double scratch_fields(Scheme scheme) {
    if (scheme == Scheme::Euler) return 4;
    if (scheme == Scheme::EulerFct) return 10;  // 4 slots, gradients, 3 face arrays
    if (scheme == Scheme::Rkl2 || scheme == Scheme::Auto) return 10;  // 7 stage vectors, gradients
    return 4;                                             // implicit: residual, gradients
}

bool implicit_scheme(Scheme scheme) {
    return scheme == Scheme::Implicit || scheme == Scheme::ImplicitBe || scheme == Scheme::Trbdf2 ||
           scheme == Scheme::Auto;
}

// One implicit system at its build (implicit.cpp build_system): the assembled operator (CSR +
// affine), the triplets (16 B per entry, diagonal included), the matrix (12 B per entry) and
// setFromTriplets' transposed copy, the ILUT factors and their ordering temporaries, measured
// at 62-72 B per operator entry (ILUT fill 4, droptol 1e-4; grids 16, 32, 64), mass and Jacobi
// diagonal; float fields add double copies of the face coefficients.
double implicit_system_bytes(const GridCounts& g, double real) {
    const double csr = 12 * g.nnz + 12 * g.c;
    const double triplets = 16 * (g.nnz + g.c);
    const double matrix = 2 * (12 * (g.nnz + g.c) + 4 * g.c);
    const double ilut = 68 * g.nnz;
    const double float_copies = real < 8 ? 9 * g.block * 8 + g.bfaces * 8 : 0;
    return csr + triplets + matrix + ilut + 16 * g.c + float_copies;
}
// Kept once built: the matrix and its ILUT factors (and mass, diagonal).
double implicit_kept_bytes(const GridCounts& g) {
    return 12 * (g.nnz + g.c) + 4 * g.c + 68 * g.nnz + 16 * g.c;
}
constexpr double kKrylovVectors = 16;  // BiCGSTAB vectors, right-hand side, copies (double)
constexpr double kImplicitCacheEntries = 16;  // implicit.cpp kCacheEntries

std::size_t status_kib(const char* key) {
    std::ifstream in("/proc/self/status");
    std::string line;
    const std::string k = key;
    while (std::getline(in, line))
        if (line.compare(0, k.size(), k) == 0) return std::strtoull(line.c_str() + k.size(), nullptr, 10);
    return 0;
}

std::string gb(double bytes) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g GB", bytes / 1e9);
    return buf;
}

}  // namespace

MemoryEstimate estimate_memory(const MemoryRun& run) {
    const GridCounts g(run.grid);
    const double real = static_cast<double>(run.real_size);
    MemoryEstimate e;
    e.metric = run.shapes * metric_bytes(g);
    e.sweep = run.shapes * sweep_bytes(g, real);
    // A solver per particle: field (64-byte aligned), patch values, the object itself; a pool
    // keeps the fields in one array.
    // Counted at capacity: a pool reserved before its particles are added never holds the old
    // and the grown array at once (docs/opencl.md "Peak memory of a pool").
    const double per_particle = g.c * real + (run.pool ? 256 : 1024);
    e.fields = run.particles * per_particle;
    e.assembly = run.shapes > 0 ? assembly_bytes(g) : 0;
    e.scratch = run.threads * scratch_fields(run.scheme) * g.c * real;
    if (implicit_scheme(run.scheme)) {
        // One system per particle size: trbdf2's two stages share one matrix (gamma = 2 - sqrt 2).
        // auto builds one only where it picks an implicit scheme: counted once.
        const double sizes = run.scheme == Scheme::Auto ? 1.0 : std::max(run.implicit_sizes, 1.0);
        const double systems = std::min(sizes, kImplicitCacheEntries);
        e.implicit = std::max(0.0, systems - 1) * implicit_kept_bytes(g) + implicit_system_bytes(g, real) +
                     run.threads * kKrylovVectors * g.c * 8;
    }
    e.extra = run.extra_bytes;
    return e;
}

double MemoryEstimate::peak() const {
    // The assembly for the stable step is freed before the sweep tables, scratch and implicit
    // systems are made, but its many small heap blocks mostly stay resident (the heap cannot
    // shrink below blocks allocated after them): counted as living with every field, which
    // over-counts a pool (it assembles at its first particle) by up to 17 % (docs/hardening.md).
    return metric + extra + fields + std::max(assembly, sweep + scratch + implicit);
}

std::string MemoryEstimate::describe() const {
    std::ostringstream s;
    s << gb(peak()) << " (metric " << gb(metric) << ", sweep tables " << gb(sweep) << ", fields "
      << gb(fields) << ", scratch " << gb(scratch);
    if (implicit > 0) s << ", implicit systems " << gb(implicit);
    if (extra > 0) s << ", engine " << gb(extra);
    s << "; stable-step assembly " << gb(assembly) << " before the run)";
    return s.str();
}

// Bytes a cgroup v2 memory limit still allows (0 when there is none or it cannot be read).
std::size_t cgroup_room_bytes() {
    std::ifstream max_in("/sys/fs/cgroup/memory.max"), cur_in("/sys/fs/cgroup/memory.current");
    std::string max_text;
    std::size_t current = 0;
    if (!(max_in >> max_text) || max_text == "max" || !(cur_in >> current)) return 0;
    const std::size_t limit = std::strtoull(max_text.c_str(), nullptr, 10);
    return limit > current ? limit - current : 1;
}

std::size_t available_memory_bytes() {
    std::ifstream in("/proc/meminfo");
    std::string key;
    std::size_t kib = 0, avail = 0;
    std::string unit;
    while (in >> key >> kib >> unit)
        if (key == "MemAvailable:") {
            avail = kib * 1024;
            break;
        }
    const std::size_t room = cgroup_room_bytes();
    if (room > 0 && (avail == 0 || room < avail)) avail = room;
    return avail;
}

std::size_t resident_memory_bytes() { return status_kib("VmRSS:") * 1024; }
std::size_t peak_resident_memory_bytes() { return status_kib("VmHWM:") * 1024; }

std::string check_fits(const MemoryRun& run, const std::string& what) {
    const std::size_t avail = available_memory_bytes();
    if (avail == 0 || run.particles <= 0) return "";
    const MemoryEstimate e = estimate_memory(run);
    if (e.peak() * 1.1 <= static_cast<double>(avail)) return "";
    std::ostringstream msg;
    msg.precision(3);
    msg << what << ": " << run.particles << " particles at grid " << run.grid
        << " (" << run.real_size * 8 << "-bit reals, scheme " << scheme_name(run.scheme) << ") need "
        << e.describe() << ", only " << gb(static_cast<double>(avail))
        << " available (MemAvailable, or the cgroup limit); stopped before allocating";
    return msg.str();
}

}  // namespace ibd
