#include "apps/cli.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <sstream>
#include <stdexcept>

#include "ibd/memory.hpp"

namespace ibd::cli {

Args::Args(int argc, char** argv, const std::set<std::string>& flags,
           const std::set<std::string>& switches, const std::string& usage)
    : usage_(usage) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            std::printf("%s", usage.c_str());
            std::exit(0);
        }
        if (switches.count(a)) {
            switches_.insert(a);
        } else if (flags.count(a)) {
            if (i + 1 >= argc) fail(a, "is missing its value");
            values_.emplace(a, argv[++i]);
        } else {
            fail(a, "is not a known argument");
        }
    }
}

void Args::fail(const std::string& flag, const std::string& why) const {
    std::fprintf(stderr, "ERROR: argument %s %s\n%s", flag.c_str(), why.c_str(), usage_.c_str());
    std::exit(2);
}

bool Args::has(const std::string& flag) const {
    return values_.count(flag) > 0 || switches_.count(flag) > 0;
}

std::string Args::text(const std::string& flag, const std::string& fallback) const {
    auto range = values_.equal_range(flag);
    if (range.first == range.second) return fallback;
    return std::prev(range.second)->second;
}

std::vector<std::string> Args::all(const std::string& flag) const {
    std::vector<std::string> out;
    auto range = values_.equal_range(flag);
    for (auto it = range.first; it != range.second; ++it) out.push_back(it->second);
    return out;
}

double Args::number(const std::string& flag, double fallback) const {
    if (!has(flag)) return fallback;
    const std::string s = text(flag, "");
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v)) fail(flag, "'" + s + "' is not a finite number");
    return v;
}

double Args::positive(const std::string& flag, double fallback) const {
    const double v = number(flag, fallback);
    if (!(v > 0)) fail(flag, "'" + text(flag, "") + "' must be > 0");
    return v;
}

long Args::integer(const std::string& flag, long fallback, long min_value, long max_value) const {
    if (!has(flag)) return fallback;
    const std::string s = text(flag, "");
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0') fail(flag, "'" + s + "' is not an integer");
    if (errno == ERANGE || v > max_value)
        fail(flag, "'" + s + "' is larger than " + std::to_string(max_value));
    if (v < min_value) fail(flag, "'" + s + "' must be >= " + std::to_string(min_value));
    return v;
}

double Args::temperature(const std::string& flag, double fallback) const {
    const double v = number(flag, fallback);
    if (!(v >= 0)) fail(flag, "'" + text(flag, "") + "' is not an absolute temperature (K, >= 0)");
    return v;
}

std::vector<double> Args::numbers(const std::string& flag, std::size_t count) const {
    const std::string s = text(flag, "");
    std::vector<double> out;
    std::stringstream in(s);
    std::string part;
    while (std::getline(in, part, ',')) {
        char* end = nullptr;
        const double v = std::strtod(part.c_str(), &end);
        if (part.empty() || *end != '\0' || !std::isfinite(v))
            fail(flag, "'" + s + "': '" + part + "' is not a finite number");
        out.push_back(v);
    }
    if (out.size() != count)
        fail(flag, "'" + s + "' must have " + std::to_string(count) + " comma-separated numbers");
    return out;
}

int report_errors(const char* needs, const std::function<int()>& body) {
    try {
        return body();
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "ERROR: out of memory (std::bad_alloc): %s more memory than this process "
                             "could get (peak resident so far %.3g GB)\n",
                     needs, static_cast<double>(ibd::peak_resident_memory_bytes()) / 1e9);
        return 4;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ERROR: %s\n", e.what());
        return 1;
    }
}

}  // namespace ibd::cli
