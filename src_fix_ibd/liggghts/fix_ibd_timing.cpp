#include "liggghts/fix_ibd_timing.hpp"


namespace ibd::lig {

namespace {
// Row names of the printed table (post/timing_chart.py reads them back).
const char* const kSectionNames[kFixSections] = {"Contact search", "Contact models", "Boundary conds",
                                                 "Solve",          "Statistics",     "Communication",
                                                 "Output",         "Other"};
}  // namespace

FixTiming::FixTiming() : timer_(std::vector<std::string>(kSectionNames, kSectionNames + kFixSections)) {}

FixTiming::Entry::Entry(FixTiming& t) : t_(&t) {
    if (t_->depth_++ > 0) return;
    t_->entered_ = PhaseTimer::Clock::now();
    t_->timer_.start(kOther);
}

FixTiming::Entry::~Entry() {
    if (--t_->depth_ > 0) return;
    t_->timer_.stop();
    t_->total_ += std::chrono::duration<double>(PhaseTimer::Clock::now() - t_->entered_).count();
}

FixTiming::Section::Section(FixTiming& t, FixSection s) : t_(&t), on_(t.depth_ > 0) {
    if (on_) t_->timer_.start(s);
}

FixTiming::Section::~Section() {
    if (on_) t_->timer_.stop();
}

void FixTiming::begin(FixSection s) {
    open_.push_back(depth_ > 0);
    if (open_.back()) timer_.start(s);
}

void FixTiming::end() {
    if (open_.empty()) return;
    if (open_.back()) timer_.stop();
    open_.pop_back();
}

void FixTiming::reset() {
    timer_.reset();
    total_ = 0;
    if (depth_ > 0) entered_ = PhaseTimer::Clock::now();
}

void FixTiming::report(MPI_Comm world, const std::string& fix_id, FILE* screen, FILE* logfile) const {
    constexpr int kRows = kFixSections + 1;  // the sections, then the fix total
    double mine[kRows], lo[kRows], hi[kRows], sum[kRows];
    for (int s = 0; s < kFixSections; ++s) mine[s] = timer_.seconds(s);
    mine[kFixSections] = total_;
    MPI_Allreduce(mine, lo, kRows, MPI_DOUBLE, MPI_MIN, world);
    MPI_Allreduce(mine, hi, kRows, MPI_DOUBLE, MPI_MAX, world);
    MPI_Allreduce(mine, sum, kRows, MPI_DOUBLE, MPI_SUM, world);
    int me = 0, ranks = 1;
    MPI_Comm_rank(world, &me);
    MPI_Comm_size(world, &ranks);
    if (me != 0) return;
    const double total = sum[kFixSections] / ranks;
    for (FILE* out : {screen, logfile}) {
        if (!out) continue;
        std::fprintf(out, "Fix %s ibd/superquadric timing (%ld thermal steps, %d procs; min/avg/max over procs):\n",
                     fix_id.c_str(), timer_.starts(kSolve), ranks);
        std::fprintf(out, "Section        |  min time  |  avg time  |  max time  | %%total\n");
        std::fprintf(out, "---------------------------------------------------------------\n");
        for (int r = 0; r < kRows; ++r) {
            const double avg = sum[r] / ranks;
            std::fprintf(out, "%-14s | %-10.6g | %-10.6g | %-10.6g | %6.2f\n",
                         r < kFixSections ? kSectionNames[r] : "Fix total", lo[r], avg, hi[r],
                         total > 0 ? 100.0 * avg / total : 0.0);
        }
        std::fprintf(out, "\n");
    }
}

}  // namespace ibd::lig
