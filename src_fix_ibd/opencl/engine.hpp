// The OpenCL engine for a ParticlePool (core/ibd/pool.hpp): the same forward Euler sub-steps as
// the CPU engine, run by kernels/ibd_diffusion.cl. No OpenCL header is needed to use it.
//
//     ibd::ocl::EngineOptions opt;
//     opt.mode = "swapped"; opt.swap_memory = 256 << 20; opt.queues = 2;
//     auto engine = ibd::ocl::make_engine<double>(opt);   // throws std::runtime_error
//     engine->advance(pool, dt);
//
// Modes (docs/opencl.md):
//   resident  each pool's fields stay in a device buffer between advances (keyed by the pool's
//             id and storage generation); an advance uploads the slots written on the host since
//             the last one (ParticlePool::written_since). The stepped slots stay on the device:
//             their statistics come down (kernels/ibd_stats.cl) and the pool holds them, fetching
//             a field when the host touches its cells (ParticlePool::hold_on_device; `summaries
//             no`, or a device without fp64: the stepped slots come down instead). On a
//             host-unified device the buffer wraps the pool's own storage (zero_copy).
//   swapped   packets of `packet` particles are staged through pinned host buffers
//             (CL_MEM_ALLOC_HOST_PTR, mapped once) on `queues` in-order queues, so the upload of
//             one packet, the compute of another and the download of a third overlap. Each
//             residency runs `residency_substeps` sub-steps (0: all of the advance). Device
//             memory for fields is bounded by `swap_memory` bytes. With zero_copy the kernels run
//             on the pool's storage packet by packet (no staging copy).
// Swapped, the host copy is current after every advance. Ledger: source heat exactly as the CPU
// engine; boundary heat from the energy balance (stored-heat change minus source heat, exact to
// round-off for the conservative operator), so energy_rel_drift carries no information for this
// engine -- check conservation with the CPU engine.
#pragma once
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ibd/pool.hpp"

namespace ibd::ocl {

struct EngineOptions {
    std::string mode = "resident";    // resident | swapped
    std::string device;               // see select_device (ocl.hpp); env IBD_OPENCL_DEVICE
    std::size_t packet = 0;           // particles per packet; 0: as many as swap_memory allows
    int queues = 2;                   // in-order queues (>= 1; >= 2 to overlap)
    std::size_t swap_memory = 0;      // device bytes for packet field buffers; 0: 64 per packet
    long residency_substeps = 0;      // K sub-steps per residency; 0: the whole advance
    std::size_t chunk = 0;            // particles per kernel launch; 0: min(packet, 256)
    std::size_t local_size = 0;       // work-items per particle; 0: 128 on GPUs, 1 otherwise
    bool poison = false;              // NaN-fill host copies while their data is on the device,
                                      // and the device scratch before each packet
    bool contract = false;            // allow fused multiply-add in the kernels
    int host_threads = 0;             // OpenMP threads for host copies; 0: default
    bool verbose = false;             // progress and choices on stderr
    bool zero_copy = true;            // on a host-unified device (pocl): resident, the device
                                      // buffer wraps the pool's storage (no second copy);
                                      // swapped, the kernels run on the pool storage too
    bool device_summaries = true;     // resident on a cl_khr_fp64 device: the stepped fields stay
                                      // on the device, their summaries (ibd_stats.cl) come down,
                                      // the pool fetches a field when the host reads it
    // Debug/test hook: called after particles [first, first + count) were handed to the
    // device (staged and, with poison, NaN-filled in the pool) and before they come back.
    std::function<void(std::size_t first, std::size_t count)> on_device;
};

// Settings an engine ended up with (after defaults and the memory budget).
struct EngineInfo {
    std::string platform, device, mode;
    std::size_t packet = 0, chunk = 0, local_size = 0, field_device_bytes = 0,
                fixed_device_bytes = 0;
    int queues = 0;
    long residency_substeps = 0;
    bool zero_copy = false;  // the kernels run on the pool's own storage (both modes)
    std::string build_options;
};

template <class Real> class OpenClEngine final : public PoolEngine<Real> {
public:
    explicit OpenClEngine(const EngineOptions& options);
    ~OpenClEngine() override;
    std::string name() const override { return "opencl"; }
    // auto: per particle the choice of the scheme "auto" where that is euler, else rkl2.
    std::vector<Scheme> schemes() const override {
        return {Scheme::Euler, Scheme::Rkl2, Scheme::EulerFct, Scheme::Auto};
    }
    PoolAdvanceReport advance(ParticlePool<Real>& pool, double dt) override;
    // Valid after the first advance (packet sizes depend on the pool).
    EngineInfo info() const;

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

template <class Real> std::unique_ptr<OpenClEngine<Real>> make_engine(const EngineOptions& o) {
    return std::make_unique<OpenClEngine<Real>>(o);
}

// Sets one option from a keyword (mode, device, packet, queues, swap_memory, residency, chunk,
// local, poison, contract, threads, verbose, zero_copy, summaries: values as text, yes/no for switches). Throws
// std::invalid_argument naming the keyword and the accepted ones.
void set_option(EngineOptions& o, const std::string& key, const std::string& value);
extern const char* const kOptionKeywords;
// Adds "opencl" to the core backend table (ibd/pool.hpp make_pool_engine).
void register_backend();

// True when at least one OpenCL platform with a device is visible (for test skips).
bool opencl_available(std::string* why = nullptr);
// "P:D platform / device" lines, one per device.
std::vector<std::string> list_devices();

// Build a kernel file on the selected device for a precision ("float" | "double"); returns
// the build options used; throws std::runtime_error with the build log on failure.
std::string compile_kernel_file(const std::string& file, const std::string& precision,
                                const std::string& device_spec = "");
// Programs built / taken from a cache so far, counted over every engine of the process (each
// engine owns its cache: ocl.hpp ProgramCache).
std::size_t program_builds();
std::size_t program_cache_hits();

// Directory the .cl files are read from: $IBD_KERNEL_DIR, else the source tree's kernels/.
std::string kernel_dir();

}  // namespace ibd::ocl
