#include "ibd/phase_timer.hpp"

#include <algorithm>
#include <stdexcept>

namespace ibd {

PhaseTimer::PhaseTimer(std::vector<std::string> names) : names_(std::move(names)), seconds_(names_.size(), 0.0), starts_(names_.size(), 0) {}

// The running phase gets the time since the last mark.
void PhaseTimer::book(Clock::time_point now) {
    if (!stack_.empty()) seconds_[stack_.back()] += std::chrono::duration<double>(now - mark_).count();
    mark_ = now;
}

void PhaseTimer::start(int p) {
    if (p < 0 || p >= phases()) throw std::out_of_range("PhaseTimer: no phase " + std::to_string(p));
    book(Clock::now());
    stack_.push_back(p);
    ++starts_[p];
}

void PhaseTimer::stop() {
    if (stack_.empty()) throw std::logic_error("PhaseTimer: stop without a running phase");
    book(Clock::now());
    stack_.pop_back();
}

double PhaseTimer::seconds(int p) const {
    double s = seconds_.at(p);
    if (!stack_.empty() && stack_.back() == p) s += std::chrono::duration<double>(Clock::now() - mark_).count();
    return s;
}

double PhaseTimer::total_seconds() const {
    double s = 0;
    for (int p = 0; p < phases(); ++p) s += seconds(p);
    return s;
}

void PhaseTimer::reset() {
    std::fill(seconds_.begin(), seconds_.end(), 0.0);
    std::fill(starts_.begin(), starts_.end(), 0L);
    mark_ = Clock::now();
}

}  // namespace ibd
