// Command-line parsing shared by ibd-solo and ibd-bench: --flag VALUE pairs; a bad argument
// prints a message naming it and exits with status 2.
#pragma once
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace ibd::cli {

class Args {
public:
    // `flags` take a value, `switches` take none.
    Args(int argc, char** argv, const std::set<std::string>& flags,
         const std::set<std::string>& switches, const std::string& usage);

    bool has(const std::string& flag) const;
    std::string text(const std::string& flag, const std::string& fallback) const;
    double number(const std::string& flag, double fallback) const;
    double positive(const std::string& flag, double fallback) const;
    // An integer in [min_value, max_value]: a value that does not fit (or overflows long) is
    // refused, never wrapped.
    long integer(const std::string& flag, long fallback, long min_value, long max_value) const;
    // A finite absolute temperature (>= 0 K).
    double temperature(const std::string& flag, double fallback) const;
    std::vector<double> numbers(const std::string& flag, std::size_t count) const;  // "a,b,c"
    std::vector<std::string> all(const std::string& flag) const;                    // repeated
    [[noreturn]] void fail(const std::string& flag, const std::string& why) const;

private:
    std::multimap<std::string, std::string> values_;
    std::set<std::string> switches_;
    std::string usage_;
};

// Runs `body` (the program after parsing) and turns what it throws into an ERROR line on stderr:
// std::bad_alloc (memory that ran out after the estimate said it fits) exits 4 naming `needs`
// and the peak resident memory, any other exception exits 1.
int report_errors(const char* needs, const std::function<int()>& body);

}  // namespace ibd::cli
