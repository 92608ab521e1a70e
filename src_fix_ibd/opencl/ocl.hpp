// Internal: the Khronos C++ bindings with the settings every file of this backend uses, the
// device choice and the program cache. Not included by engine.hpp users.
#pragma once
#ifndef CL_HPP_TARGET_OPENCL_VERSION
#define CL_HPP_TARGET_OPENCL_VERSION 120
#endif
#define CL_HPP_MINIMUM_OPENCL_VERSION 120
#define CL_HPP_ENABLE_EXCEPTIONS
#include <CL/opencl.hpp>

#include <cstddef>
#include <map>
#include <mutex>
#include <ostream>
#include <string>
#include <vector>

namespace ibd::ocl {

// One chosen device and its context.
struct DeviceChoice {
    cl::Platform platform;
    cl::Device device;
    cl::Context context;
    int platform_index = -1, device_index = -1;
    std::string platform_name, device_name;
    bool is_gpu = false;
    bool has_fp64 = false;
    std::size_t global_mem = 0;
};

// spec: "" (first GPU, else first device, of the first platform not known to be bad), "P" or
// "P:D" (indices), or a case-insensitive substring of "platform / device". Known-bad platforms
// (and names listed in $IBD_OPENCL_SKIP, comma-separated) are skipped with a message on `log`
// unless named explicitly by index. Throws
// std::runtime_error with a clear message when nothing matches or no platform exists.
DeviceChoice select_device(const std::string& spec, std::ostream* log);

// How an engine keeps the fields on the device (docs/opencl.md): the word of EngineOptions::mode
// and of the `mode` keyword, parsed once (the engine's constructor and option setter).
enum class EngineMode { Resident, Swapped };
// The mode named `word` ("resident", "swapped"); false for any other word.
bool parse_engine_mode(const std::string& word, EngineMode& out);

// Built programs, keyed by context, source text and options; owned by whoever builds (each
// engine has its own, as it has its own context: programs and contexts are freed with it). A
// build failure throws std::runtime_error naming the file, the options and CL_PROGRAM_BUILD_LOG.
class ProgramCache {
public:
    cl::Program get(const DeviceChoice& dev, const std::string& file, const std::string& options);
    std::size_t builds() const { return builds_; }
    std::size_t hits() const { return hits_; }

private:
    std::mutex mutex_;
    std::map<std::string, cl::Program> cache_;
    std::size_t builds_ = 0, hits_ = 0;
};

// Options for kernels/ibd_diffusion.cl: -I <kernel dir>, precision, contraction, and a hash
// of ibd_kernel.h (so an on-disk driver cache never serves a stale header).
std::string build_options(bool double_precision, bool contract);

// Text of a kernel file (.cl or .h) from kernel_dir().
std::string read_kernel_file(const std::string& file);

// "OpenCL error -5 (CL_OUT_OF_RESOURCES) in clEnqueueNDRangeKernel".
std::string describe(const cl::Error& e);

}  // namespace ibd::ocl
