// error_estimate at deck level (docs/accuracy.md, "The estimate inside the fix"): LIGGGHTS
// embedded, one sphere cooled through its surface with `error_estimate every 20 sample 1`; the
// four entries f_heat[14..17] equal the core estimate of the same particle and state bit for bit
// (the fix steps exactly as ibd::ParticleSolver), and the time estimate is within a factor 2 of
// the true time error of that thermal step.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <string>
#include <vector>

#include "fix.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "ibd/error_estimate.hpp"
#include "embedded_liggghts.hpp"
#include "liggghts/ibd_liggghts.hpp"
#include "test_metrics.hpp"

namespace {

std::vector<std::string> deck(int grid, double timestep) {
    char dt[64];
    std::snprintf(dt, sizeof dt, "timestep %.17g", timestep);
    std::vector<std::string> lines = ibd::test::one_type_granular_box("f f f", "-0.01 0.01 -0.01 0.01 -0.01 0.01");
    lines.insert(lines.end(),
                 {dt, "create_atoms 1 single 0 0 0 units box", "set atom 1 diameter 0.002 density 2500",
                  "fix heat all ibd/superquadric grid " + std::to_string(grid) +
                      " shape 1 1e-3 1e-3 1e-3 2 initial_temperature 400 every 1 density atom "
                      "surface_temperature all 300 error_estimate every 20 sample 1",
                  "run 20"});
    return lines;
}

// The same particle in the core: sphere of radius 1 mm, k 2, rho 2500, cp 1000, surface 300 K.
std::unique_ptr<ibd::ParticleSolver> core_particle(int grid) {
    auto s = ibd::make_solver({1e-3, 1e-3, 1e-3, 2}, grid, {2, 2500, 1000},
                              ibd::Boundary::from_rules(grid, {{ibd::PatchSelector::All, ibd::PatchBc::dirichlet(300)}}));
    s->fill(400);
    return s;
}

double rms_diff(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& vol) {
    double sum = 0, total = 0;
    for (std::size_t c = 0; c < a.size(); ++c) {
        sum += vol[c] * (a[c] - b[c]) * (a[c] - b[c]);
        total += vol[c];
    }
    return std::sqrt(sum / total);
}

std::vector<double> stepped(const ibd::ParticleSolver& s, double dt, const std::string& scheme, int pieces) {
    auto c = ibd::copy_solver(s);
    for (int k = 0; k < pieces; ++k) EXPECT_TRUE(c->advance(dt / pieces, scheme).ok);
    return ibd::field_of(*c);
}

}  // namespace

TEST(EmbeddedEstimate, DeckEqualsCoreAndTimeWithinFactorTwo) {
    for (int grid : {8, 12}) {
        for (double factor : {1.0, 10.0}) {
            auto s = core_particle(grid);
            const double dt = factor * s->stable_dt();
            auto* lmp = ibd::test::quiet_liggghts();
            ibd::test::run_lines(lmp, deck(grid, dt));
            LAMMPS_NS::Fix* fix = lmp->modify->fix[lmp->modify->find_fix("heat")];
            // The estimate of thermal step 20 is taken before it advances: from the state after 19.
            for (int k = 0; k < 19; ++k) ASSERT_TRUE(s->advance(dt, "auto").ok);
            const ibd::StepErrors est = ibd::estimate_step_errors(*s, dt, ibd::Scheme::Auto);
            ASSERT_TRUE(est.ok) << est.message;
            EXPECT_EQ(fix->compute_vector(13), est.time_K);  // no walls: f_heat[14..17]
            EXPECT_EQ(fix->compute_vector(14), est.time_K);  // sample of 1: max = mean
            EXPECT_EQ(fix->compute_vector(15), est.grid_K);
            EXPECT_EQ(fix->compute_vector(16), est.grid_K);
            // True time error: against TR-BDF2 on 32 and 64 pieces, extrapolated.
            const std::vector<double> a = stepped(*s, dt, "trbdf2", 32), b = stepped(*s, dt, "trbdf2", 64);
            std::vector<double> exact(a.size());
            for (std::size_t c = 0; c < a.size(); ++c) exact[c] = b[c] + (b[c] - a[c]) / 3;
            const double truth = rms_diff(stepped(*s, dt, "auto", 1), exact, s->metric().volume());
            std::printf("deck grid %d dt %4.1fx bound (%s): time estimate %.4e K, true %.4e K (%.2f); grid estimate %.4e K\n",
                        grid, factor, est.scheme.c_str(), est.time_K, truth, est.time_K / truth, est.grid_K);
            EXPECT_GE(est.time_K / truth, 0.5);
            EXPECT_LE(est.time_K / truth, 2.0);
            delete lmp;
        }
    }
}
