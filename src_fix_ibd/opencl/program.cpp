// Kernel sources and the program cache.
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "opencl/engine.hpp"
#include "opencl/ocl.hpp"

#ifndef IBD_KERNEL_SOURCE_DIR
#error "IBD_KERNEL_SOURCE_DIR must name the kernels/ directory (set by opencl/CMakeLists.txt)"
#endif

namespace ibd::ocl {

std::string kernel_dir() {
    if (const char* env = std::getenv("IBD_KERNEL_DIR"))
        if (*env) return env;
    return IBD_KERNEL_SOURCE_DIR;
}

std::string read_kernel_file(const std::string& file) {
    const std::string path = kernel_dir() + "/" + file;
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw std::runtime_error("cannot read OpenCL kernel file " + path +
                                 " (set IBD_KERNEL_DIR to the kernels/ directory)");
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

std::string build_options(bool double_precision, bool contract) {
    const std::string dir = kernel_dir();
    if (dir.find_first_of(" \t\"'") != std::string::npos)  // drivers differ on quoting
        throw std::runtime_error("kernel directory '" + dir + "' contains blanks or quotes; " +
                                 "set IBD_KERNEL_DIR to a path without them");
    std::ostringstream o;
    o << "-cl-std=CL1.2 -I " << dir << " -D ibd_real="
      << (double_precision ? "double -D IBD_DOUBLE=1" : "float");
    if (!contract) o << " -D IBD_NO_CONTRACT=1";
    o << " -D IBD_KERNEL_HASH=0x" << std::hex
      << (std::hash<std::string>{}(read_kernel_file("ibd_kernel.h") + read_kernel_file("ibd_cl_prelude.h")) &
          0xffffffffffffULL);
    return o.str();
}

bool parse_engine_mode(const std::string& word, EngineMode& out) {
    if (word != "resident" && word != "swapped") return false;
    out = word == "resident" ? EngineMode::Resident : EngineMode::Swapped;
    return true;
}

namespace {
// Counts over every ProgramCache of the process (program_builds, program_cache_hits): statistics
// for tests and logs, not state anything reads back.
std::atomic<std::size_t> g_builds{0}, g_hits{0};
}  // namespace

cl::Program ProgramCache::get(const DeviceChoice& dev, const std::string& file,
                              const std::string& options) {
    const std::string source = read_kernel_file(file);
    // The context's handle is a safe key: every cached program holds a reference to its context
    // (OpenCL retains it), so no context of a cached program is freed and its handle reused.
    std::ostringstream key;
    key << reinterpret_cast<std::uintptr_t>(dev.context()) << '\0' << options << '\0' << source;
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = cache_.find(key.str());
    if (it != cache_.end()) {
        ++hits_;
        ++g_hits;
        return it->second;
    }
    cl::Program program(dev.context, source);
    try {
        program.build({dev.device}, options.c_str());
    } catch (const cl::Error& e) {
        std::string log;
        try {
            log = program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(dev.device);
        } catch (const cl::Error&) {
            log = "(no build log)";
        }
        throw std::runtime_error("OpenCL build of " + kernel_dir() + "/" + file + " failed (" +
                                 describe(e) + ") on '" + dev.device_name + "'\n  options: " +
                                 options + "\n  CL_PROGRAM_BUILD_LOG:\n" + log);
    }
    ++builds_;
    ++g_builds;
    cache_.emplace(key.str(), program);
    return program;
}

std::string compile_kernel_file(const std::string& file, const std::string& precision,
                                const std::string& device_spec) {
    if (precision != "float" && precision != "double")
        throw std::invalid_argument("precision must be float or double, not '" + precision + "'");
    const DeviceChoice dev = select_device(device_spec, nullptr);
    const bool dbl = precision == "double";
    if (dbl && !dev.has_fp64)
        throw std::runtime_error("device '" + dev.device_name + "' has no cl_khr_fp64");
    const std::string options = build_options(dbl, false);
    try {
        ProgramCache programs;  // a check that the file builds: nothing to keep
        programs.get(dev, file, options);
    } catch (const cl::Error& e) {
        throw std::runtime_error(describe(e));
    }
    return options;
}

std::size_t program_builds() { return g_builds; }
std::size_t program_cache_hits() { return g_hits; }

}  // namespace ibd::ocl
