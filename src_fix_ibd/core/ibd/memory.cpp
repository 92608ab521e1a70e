#include "ibd/memory.hpp"

#include <fstream>
#include <sstream>

namespace ibd {

std::size_t available_memory_bytes() {
    std::ifstream in("/proc/meminfo");
    std::string key;
    std::size_t kib = 0;
    std::string unit;
    while (in >> key >> kib >> unit)
        if (key == "MemAvailable:") return kib * 1024;
    return 0;
}

std::size_t particle_resident_estimate(int n, std::size_t real_size) {
    const std::size_t cells = static_cast<std::size_t>(n) * n * n;
    return cells * real_size + 512;  // field + ledger, patch table and bookkeeping
}

std::string check_fits(double particles, int n, std::size_t real_size, const std::string& what) {
    const std::size_t avail = available_memory_bytes();
    if (avail == 0 || particles <= 0) return "";
    const double need = particles * static_cast<double>(particle_resident_estimate(n, real_size));
    if (need * 1.1 <= static_cast<double>(avail)) return "";
    std::ostringstream msg;
    msg.precision(3);
    msg << what << ": " << particles << " particles at grid " << n << " (" << real_size * 8
        << "-bit reals) need " << need / 1e9 << " GB, only " << static_cast<double>(avail) / 1e9
        << " GB available (MemAvailable); stopped before allocating";
    return msg.str();
}

}  // namespace ibd
