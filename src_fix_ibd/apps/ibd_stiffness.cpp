// ibd-stiffness: how much the singular cube corners shrink the explicit time step.
// For each grid N, sharpness m and axis ratio a:b:c (largest semi-axis L = 1, k = rho c_p = 1,
// every boundary face Dirichlet, the stiffest case) it prints
//   gershgorin_ratio = dt_FE(Gershgorin, the bound the code uses) / (h^2 / (6 alpha)),
//   power_ratio      = 2 / lambda_max(M^-1 A) / (h^2 / (6 alpha))   (power iteration),
// h = 2 L / N: the forward-Euler limit h^2/(6 alpha) of a uniform N^3 grid on the cube of side
// 2L (the bounding cube of the largest semi-axis). Also ||A - A^T||_F / ||A||_F, and with
// --spectrum N the full spectrum of M^-1 A on grids <= N (dense, max |Im| / max |lambda|).
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <Eigen/Sparse>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli.hpp"
#include "ibd/operator.hpp"

namespace {

const char* kUsage =
    "usage: ibd-stiffness [--grids 8,16,32,64] [--m 2,4,6,20] [--axes 1:1:1,4:1:1,10:1:1]\n"
    "                     [--power-max 32] [--spectrum 0] [--iterations 20000] [--csv]\n";

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::stringstream in(s);
    for (std::string w; std::getline(in, w, sep);) out.push_back(w);
    return out;
}

struct Row {
    int n;
    double m, a, b, c;
    double gershgorin_ratio = 0, power_ratio = NAN, asym = NAN, power_res = NAN, max_imag = NAN;
};

// Largest |lambda| of M^-1 A by power iteration with Rayleigh quotient; returns lambda and
// writes the relative eigen-residual ||Bx - lambda x|| / |lambda|.
double power_lambda(const ibd::SparseOperator& a, const std::vector<double>& inv_vol, long iters,
                    double& residual) {
    const int n = a.rows;
    std::vector<double> x(n), y(n);
    for (int i = 0; i < n; ++i) x[i] = std::sin(1.0 + 7.3 * i);  // generic start
    double lambda = 0;
    for (long it = 0; it < iters; ++it) {
        a.multiply(x.data(), y.data());
        double xy = 0, xx = 0;
        for (int i = 0; i < n; ++i) {
            y[i] *= inv_vol[i];
            xy += x[i] * y[i];
            xx += x[i] * x[i];
        }
        const double next = xy / xx;
        double res = 0, yn = 0;
        for (int i = 0; i < n; ++i) {
            res += (y[i] - next * x[i]) * (y[i] - next * x[i]);
            yn += y[i] * y[i];
        }
        residual = std::sqrt(res / xx) / std::fabs(next);
        lambda = next;
        for (int i = 0; i < n; ++i) x[i] = y[i] / std::sqrt(yn);
        if (residual < 1e-6) break;
    }
    return lambda;
}

double asymmetry(const ibd::SparseOperator& a) {
    Eigen::SparseMatrix<double> m(a.rows, a.rows);
    std::vector<Eigen::Triplet<double>> t;
    for (int r = 0; r < a.rows; ++r)
        for (int p = a.row_ptr[r]; p < a.row_ptr[r + 1]; ++p) t.emplace_back(r, a.col[p], a.val[p]);
    m.setFromTriplets(t.begin(), t.end());
    Eigen::SparseMatrix<double> mt = m.transpose();
    return (m - mt).norm() / m.norm();
}

double max_imag_fraction(const ibd::SparseOperator& a, const std::vector<double>& inv_vol) {
    Eigen::MatrixXd d = Eigen::MatrixXd::Zero(a.rows, a.rows);
    for (int r = 0; r < a.rows; ++r)
        for (int p = a.row_ptr[r]; p < a.row_ptr[r + 1]; ++p) d(r, a.col[p]) = a.val[p] * inv_vol[r];
    Eigen::EigenSolver<Eigen::MatrixXd> es(d, false);
    double im = 0, mag = 0;
    for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
        im = std::max(im, std::fabs(es.eigenvalues()[i].imag()));
        mag = std::max(mag, std::abs(es.eigenvalues()[i]));
    }
    return im / mag;
}

Row measure(int n, double m, double a, double b, double c, int power_max, int spectrum_max,
            long iters) {
    using namespace ibd;
    Row row{n, m, a, b, c};
    const ScaledShape s = normalise(Shape{a, b, c, m});
    const Metric metric(s.unit, n);
    const Boundary bc = Boundary::from_rules(n, {{PatchSelector::All, PatchBc::dirichlet(0)}});
    const double h = 2.0 / n, uniform = h * h / 6.0;
    row.gershgorin_ratio = 2.0 / rate_bounds_unit(metric, bc, 1.0).gershgorin / uniform;
    if (n > power_max && n > spectrum_max) return row;
    const std::vector<double> patch = bc.packed<double>();
    const SparseOperator op = assemble(make_view<double>(metric, *bc.map, patch.data(), 1.0, 1.0));
    row.asym = asymmetry(op);
    if (n <= power_max)
        row.power_ratio = 2.0 / std::fabs(power_lambda(op, metric.inv_volume<double>(), iters,
                                                       row.power_res)) / uniform;
    if (n <= spectrum_max) row.max_imag = max_imag_fraction(op, metric.inv_volume<double>());
    return row;
}

}  // namespace

int main(int argc, char** argv) {
    const ibd::cli::Args args(argc, argv,
                              {"--grids", "--m", "--axes", "--power-max", "--spectrum",
                               "--iterations"},
                              {"--csv"}, kUsage);
    const bool csv = args.has("--csv");
    const int power_max = static_cast<int>(args.integer("--power-max", 32, 0, 1024));
    const int spectrum_max = static_cast<int>(args.integer("--spectrum", 0, 0, 64));
    const long iters = args.integer("--iterations", 20000, 1, 1000000000);
    if (csv)
        std::printf("grid,m,axes,gershgorin_ratio,power_ratio,power_residual,asymmetry,max_imag\n");
    else
        std::printf("| grid | m | a:b:c | dt_FE/(h^2/6a) Gershgorin | dt_FE/(h^2/6a) power | "
                    "power resid | ‖A-Aᵀ‖/‖A‖ | max|Im λ|/max|λ| |\n|---|---|---|---|---|---|---|---|\n");
    for (const std::string& ax : split(args.text("--axes", "1:1:1,4:1:1,10:1:1"), ','))
        for (const std::string& ms : split(args.text("--m", "2,4,6,20"), ','))
            for (const std::string& gs : split(args.text("--grids", "8,16,32,64"), ',')) {
                const std::vector<std::string> abc = split(ax, ':');
                if (abc.size() != 3) args.fail("--axes", "'" + ax + "' is not a:b:c");
                const Row r = measure(std::stoi(gs), std::stod(ms), std::stod(abc[0]),
                                      std::stod(abc[1]), std::stod(abc[2]), power_max,
                                      spectrum_max, iters);
                std::printf(csv ? "%d,%g,%s,%.4g,%.4g,%.2g,%.3g,%.3g\n"
                                : "| %d | %g | %s | %.4g | %.4g | %.2g | %.3g | %.3g |\n",
                            r.n, r.m, ax.c_str(), r.gershgorin_ratio, r.power_ratio, r.power_res,
                            r.asym, r.max_imag);
                std::fflush(stdout);
            }
    return 0;
}
