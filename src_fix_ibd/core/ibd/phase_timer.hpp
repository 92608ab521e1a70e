// Wall time per named phase of a program, exclusive of nested phases: while phase B runs
// inside phase A, only B's clock runs, so the phases of one entry point add up to the time
// spent in it (what the fix's timing breakdown prints, docs/performance.md).
#pragma once
#include <chrono>
#include <string>
#include <vector>

namespace ibd {

class PhaseTimer {
public:
    using Clock = std::chrono::steady_clock;
    explicit PhaseTimer(std::vector<std::string> names);

    // Phase `p` starts; the phase running so far pauses until the matching stop().
    void start(int p);
    // The innermost running phase stops; the one it interrupted resumes.
    void stop();
    // Starts a phase for the lifetime of the returned object.
    class Scope {
    public:
        Scope(PhaseTimer& t, int p) : t_(&t) { t_->start(p); }
        ~Scope() { t_->stop(); }
        Scope(const Scope&) = delete;
        Scope& operator=(const Scope&) = delete;

    private:
        PhaseTimer* t_;
    };
    Scope scope(int p) { return Scope(*this, p); }

    int phases() const { return static_cast<int>(names_.size()); }
    const std::string& name(int p) const { return names_[p]; }
    // Seconds booked to phase p so far (a running phase up to now).
    double seconds(int p) const;
    double total_seconds() const;  // sum over the phases
    long starts(int p) const { return starts_.at(p); }  // times phase p was started
    bool running() const { return !stack_.empty(); }
    // Zero every phase; a running phase keeps running and counts from now.
    void reset();

private:
    void book(Clock::time_point now);
    std::vector<std::string> names_;
    std::vector<double> seconds_;
    std::vector<long> starts_;
    std::vector<int> stack_;
    Clock::time_point mark_{};
};

}  // namespace ibd
