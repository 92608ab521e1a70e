// The RKL2 stage recurrence (Meyer, Balsara & Aslam 2014, eqs. 16-18; docs/method.md 5.3) on
// stage increments, with the heat each stage lets in carried through the same recurrence:
// shared by rkl2.cpp (constant properties) and properties.cpp (k(T), c_p(T) tables).
#pragma once
#include <algorithm>
#include <cstddef>
#include <vector>

namespace ibd::schemes {

// Heat entered by the current stage, tracked with the stage recurrence itself so that the ledger
// matches the update exactly (the stage is an affine combination of fields and rates).
struct StageHeat {
    double boundary = 0, source = 0, generated = 0;
};

// One super-step of `stages` stages and length tau (k = rkl2_coefficients(stages)). The stages
// are kept as increments D_j = Y_j - Y_0 (the recurrence is the same with the Y_0 term dropped,
// since mu + nu + (1 - mu - nu) = 1), so that rounding, in float above all, is relative to the
// change of the field and not to the field itself. m0: the rate at Y_0, b0 and g0 its boundary
// and generated heat rates, src the point sources' rate; stage_rate(d, generated) fills `rate`
// with the rate at the stage whose increments are d and returns its boundary heat rate (its
// generated rate in `generated`). buf: three arrays of `cells`. Returns the final increments (one
// of buf); `heat` is what the super-step let in.
template <class Real, class StageRate>
const Real* rkl2_increments(std::size_t cells, int stages, double tau, const std::vector<double>& k,
                            const Real* m0, Real* rate, Real* const* buf, double src, double b0,
                            double g0, StageRate&& stage_rate, StageHeat& heat) {
    // Stage 1: D1 = mu~_1 tau M(Y0); D0 = 0.
    const double mut1 = k[0];
    Real* prev2 = buf[2];
    Real* prev1 = buf[0];
    std::fill(prev2, prev2 + cells, Real(0));
    for (std::size_t c = 0; c < cells; ++c) prev1[c] = Real(mut1 * tau) * m0[c];
    StageHeat h2{}, h1{mut1 * tau * b0, mut1 * tau * src, mut1 * tau * g0};
    for (int j = 2; j <= stages; ++j) {
        const double* kj = k.data() + 1 + 4 * (j - 2);
        const double mu = kj[0], nu = kj[1], mut = kj[2], gat = kj[3];
        double g_prev = 0;
        const double b_prev = stage_rate(static_cast<const Real*>(prev1), g_prev);
        Real* out = buf[(j - 1) % 3];
        const Real c1 = Real(mu), c2 = Real(nu), e1 = Real(mut * tau), e0 = Real(gat * tau);
        for (std::size_t c = 0; c < cells; ++c) out[c] = c1 * prev1[c] + c2 * prev2[c] + e1 * rate[c] + e0 * m0[c];
        const StageHeat hj{mu * h1.boundary + nu * h2.boundary + mut * tau * b_prev + gat * tau * b0,
                           mu * h1.source + nu * h2.source + (mut + gat) * tau * src,
                           mu * h1.generated + nu * h2.generated + mut * tau * g_prev + gat * tau * g0};
        h2 = h1;
        h1 = hj;
        prev2 = prev1;
        prev1 = out;
    }
    heat = h1;
    return prev1;
}

}  // namespace ibd::schemes
