// ibd-solo: one superquadric particle, no LIGGGHTS. See README "ibd-solo".
#include <chrono>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <fstream>
#include <limits>
#include <new>
#include <sstream>
#include <stdexcept>

#include "apps/cli.hpp"
#include "ibd/anisotropy.hpp"
#include "ibd/integrator.hpp"
#include "ibd/json.hpp"
#include "ibd/memory.hpp"
#include "ibd/properties.hpp"
#include "ibd/reference.hpp"
#include "ibd/solver.hpp"
#include "io/slice.hpp"
#include "io/vtk_writer.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

const char* kUsage =
    "usage: ibd-solo --shape a,b,c,m[,n2] --grid N --k K --rho RHO --cp CP --init T0 --t-end T\n"
    "                [--dt DT] [--scheme NAME] [--precision double|float]\n"
    "                [--bc PATCH:dirichlet:T | PATCH:neumann:FLUX | PATCH:robin:H:TINF ...]\n"
    "                [--corner-width W] [--reference sphere] [--vtk FILE]\n"
    "                [--slice FILE [--slice-times t1,t2,...]] [--threads N] [--json]\n"
    "                [--max-sweeps N]\n"
    "                [--source Q] [--source-total W] [--arrhenius Q,A,E] [--stop-above T]\n"
    "                [--k-tensor K11,K22,K33,K12,K13,K23 | 9 entries row by row]\n"
    "                [--k-table T1:k1,T2:k2,...] [--cp-table T1:c1,T2:c2,...]\n"
    "  --shape: (|x/a|^n2 + |y/b|^n2)^(m/n2) + |z/c|^m = 1 (LIGGGHTS blockiness n1 = m, n2; default n2 = m).\n"
    "  PATCH: all +x -x +y -y +z -z corners rest; later --bc rules override earlier ones,\n"
    "  'rest' takes only faces no earlier rule took; unassigned faces are adiabatic.\n"
    "  --dt: output interval; each interval is sub-cycled within the scheme's stable step.\n"
    "  --max-sweeps: most kernel sweeps one interval may take (default and largest 1e7); an\n"
    "  interval that needs more stops the run (exit 3) before any work.\n"
    "  Temperatures (--init, dirichlet T, robin TINF) are absolute: K, >= 0.\n"
    "  --reference sphere: error against the series solution (a = b = c, m = 2, one 'all'\n"
    "  rule, dirichlet or robin).\n"
    "  --slice: central slice z = 0 as JSON at --t-end, or with --slice-times one file per time,\n"
    "  FILE with '%d' replaced by the time's index (FILE_%d.json when it has no '%d').\n"
    "  Heat generated inside (docs/sources.md): --source Q W/m^3 (constant), --source-total W\n"
    "  (spread over the volume), --arrhenius Q,A,E: rho Q A exp(-E/(R T)), Q J/kg, A 1/s,\n"
    "  E J/mol (rho from --rho). --stop-above T: stop (exit 0, \"stopped\": true) once the\n"
    "  hottest cell exceeds T K after an output interval (runaway detection).\n"
    "  --k-tensor: anisotropic conductivity W/(m K) in the body frame (symmetric positive\n"
    "  definite), replaces --k.\n"
    "  --k-table, --cp-table: k(T) W/(m K), c_p(T) J/(kg K), piecewise linear, constant outside\n"
    "  the table (docs/sources.md); they replace --k, --cp; schemes euler, rkl2, auto.\n";

constexpr long kMaxGrid = 1024;          // n^3 < 2^31: the kernels index cells with int
constexpr long kMaxThreads = 4096;
constexpr double kMaxIntervals = 1e9;     // --t-end / --dt: the advance calls of a run

std::string number_text(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

// --k-tensor (docs/sources.md, "Anisotropic conductivity"): 6 entries K11,K22,K33,K12,K13,K23 or
// 9 row by row; a tensor that is not symmetric positive definite names the flag.
ibd::ConductivityTensor conductivity_from(const ibd::cli::Args& args) {
    ibd::ConductivityTensor out;
    if (!args.has("--k-tensor")) {
        out.k = args.positive("--k", 1);
        return out;
    }
    if (args.has("--k")) args.fail("--k-tensor", "replaces --k: give one of them");
    const std::string text = args.text("--k-tensor", "");
    const std::vector<double> v =
        args.numbers("--k-tensor", std::count(text.begin(), text.end(), ',') == 8 ? 9 : 6);
    ibd::Mat3 k{};
    if (v.size() == 9) {
        for (int i = 0; i < 9; ++i) k[i / 3][i % 3] = v[i];
    } else {
        k = {{{v[0], v[3], v[4]}, {v[3], v[1], v[5]}, {v[4], v[5], v[2]}}};
    }
    if (const std::string bad = ibd::split_conductivity(k, out); !bad.empty()) args.fail("--k-tensor", bad);
    return out;
}

// --source, --source-total, --arrhenius Q,A,E (docs/sources.md); a bad value names its flag.
ibd::HeatGeneration generation_from(const ibd::cli::Args& args) {
    ibd::HeatGeneration g;
    g.q_vol = args.number("--source", 0);
    if (!std::isfinite(g.q_vol)) args.fail("--source", number_text(g.q_vol) + " W/m^3 must be finite");
    g.total_W = args.number("--source-total", 0);
    if (!std::isfinite(g.total_W)) args.fail("--source-total", number_text(g.total_W) + " W must be finite");
    if (args.has("--arrhenius")) {
        const std::vector<double> qae = args.numbers("--arrhenius", 3);
        const char* names[3] = {"Q", "A", "E"};
        for (int i = 0; i < 3; ++i)
            if (!(qae[i] >= 0) || !std::isfinite(qae[i]))
                args.fail("--arrhenius", std::string(names[i]) + " = " + number_text(qae[i]) +
                                             " must be finite and >= 0 (Q J/kg, A 1/s, E J/mol)");
        g.arrhenius_Q = qae[0];
        g.arrhenius_A = qae[1];
        g.arrhenius_E = qae[2];
    }
    return g;
}

// --k-table, --cp-table (docs/sources.md, "Temperature-dependent properties"): "T1:v1,T2:v2,...";
// a bad table names its flag. Null without either flag.
std::shared_ptr<ibd::PropertyTables> tables_from(const ibd::cli::Args& args, const std::string& scheme) {
    if (!args.has("--k-table") && !args.has("--cp-table")) return nullptr;
    auto tables = std::make_shared<ibd::PropertyTables>();
    const std::pair<const char*, const char*> flags[] = {{"--k-table", "k"}, {"--cp-table", "c_p"}};
    for (const auto& [flag, name] : flags) {
        if (!args.has(flag)) continue;
        ibd::PropertyTable& table = std::string(name) == "k" ? tables->k : tables->cp;
        if (const std::string bad = ibd::parse_table(name, args.text(flag, ""), table); !bad.empty())
            args.fail(flag, bad);
    }
    if (args.has("--k-table") && (args.has("--k") || args.has("--k-tensor")))
        args.fail("--k-table", "replaces --k and --k-tensor: give one of them");
    if (args.has("--cp-table") && args.has("--cp")) args.fail("--cp-table", "replaces --cp: give one of them");
    if (ibd::Scheme id; ibd::parse_scheme(scheme, id))  // an unknown name is --scheme's own error
        if (const std::string bad = ibd::property_scheme_error(id); !bad.empty()) args.fail("--scheme", bad);
    return tables;
}

struct Reference {
    bool enabled = false;
    bool robin = false;
    double t_surface = 0;  // Dirichlet value or fluid temperature
    double biot = 0;
};

Reference reference_for(const ibd::cli::Args& args, const ibd::Shape& shape,
                        const std::vector<std::pair<ibd::PatchSelector, ibd::PatchBc>>& rules,
                        const ibd::Material& mat) {
    Reference ref;
    if (!args.has("--reference")) return ref;
    if (args.text("--reference", "") != "sphere")
        args.fail("--reference", "'" + args.text("--reference", "") + "' is not known (sphere)");
    if (!(shape.a == shape.b && shape.b == shape.c && shape.m == 2.0 && !shape.two_exponents()))
        args.fail("--reference", "sphere needs --shape R,R,R,2");
    if (rules.size() != 1 || rules[0].first != ibd::PatchSelector::All ||
        rules[0].second.type == IBD_BC_NEUMANN)
        args.fail("--reference", "sphere needs exactly one --bc all:dirichlet:T or all:robin:H:TINF");
    ref.enabled = true;
    ref.robin = rules[0].second.type == IBD_BC_ROBIN;
    ref.t_surface = ref.robin ? rules[0].second.t_inf : rules[0].second.value;
    ref.biot = rules[0].second.h * shape.a / mat.k;
    return ref;
}

double reference_value(const Reference& ref, double r, double t, double t0, double alpha, double radius) {
    const double theta = ref.robin ? ibd::reference::sphere_robin(r, t, alpha, radius, ref.biot)
                                   : ibd::reference::sphere_dirichlet(r, t, alpha, radius);
    return ref.t_surface + (t0 - ref.t_surface) * theta;
}

std::vector<std::string> split_list(const std::string& s) {
    std::vector<std::string> out;
    std::string part;
    std::stringstream in(s);
    while (std::getline(in, part, ',')) out.push_back(part);
    return out;
}

std::string slice_file(const std::string& pattern, std::size_t index) {
    const std::size_t at = pattern.find("%d");
    if (at == std::string::npos) return pattern + "_" + std::to_string(index) + ".json";
    return pattern.substr(0, at) + std::to_string(index) + pattern.substr(at + 2);
}

void write_slice(const ibd::cli::Args& args, const std::string& path, const ibd::ParticleSolver& s,
                 double time) {
    std::ofstream f(path);
    if (!f) args.fail("--slice", "cannot open '" + path + "' for writing");
    f << ibd::io::central_slice_json(s, time) << "\n";
}

}  // namespace

int run_solo(int argc, char** argv) {
    using namespace ibd;
    const std::size_t baseline_rss = resident_memory_bytes();  // before any grid exists
    const cli::Args args(argc, argv,
                         {"--shape", "--grid", "--k", "--rho", "--cp", "--init", "--t-end", "--dt",
                          "--scheme", "--bc", "--precision", "--reference", "--vtk", "--slice",
                          "--corner-width", "--threads", "--slice-times", "--max-sweeps",
                          "--source", "--source-total", "--arrhenius", "--stop-above", "--k-tensor",
                          "--k-table", "--cp-table"},
                         {"--json"}, kUsage);
    for (const char* req : {"--shape", "--grid", "--init", "--t-end"})
        if (!args.has(req)) args.fail(req, "is required");

    // a,b,c,m or a,b,c,n1,n2 (n1 the exponent of z, n2 of the x-y cross-section, as LIGGGHTS)
    const std::string shape_text = args.text("--shape", "");
    const std::vector<double> sv =
        args.numbers("--shape", std::count(shape_text.begin(), shape_text.end(), ',') == 4 ? 5 : 4);
    const Shape shape{sv[0], sv[1], sv[2], sv[3], sv.size() == 5 ? sv[4] : 0.0};
    if (sv.size() == 5 && !validate_sharpness("n2", sv[4]).empty())
        args.fail("--shape", validate_sharpness("n2", sv[4]));
    if (const std::string bad = shape.validate(); !bad.empty()) args.fail("--shape", bad);
    const int n = static_cast<int>(args.integer("--grid", 16, 4, kMaxGrid));
    const ConductivityTensor conductivity = conductivity_from(args);
    Material mat{conductivity.k, args.positive("--rho", 1), args.positive("--cp", 1)};
    const double t0 = args.temperature("--init", 0);
    const std::string scheme_name = args.text("--scheme", "euler");
    const std::shared_ptr<PropertyTables> tables = tables_from(args, scheme_name);
    if (tables && !tables->k.empty()) mat.k = tables->k.value(t0);  // the scales' k (Biot number)
    if (tables && !tables->cp.empty()) mat.cp = tables->cp.value(t0);
    const double t_end = args.number("--t-end", 0);
    if (t_end < 0) args.fail("--t-end", "must be >= 0");
    const double dt_out = args.has("--dt") ? args.positive("--dt", 1) : t_end;
    if (t_end / dt_out > kMaxIntervals)
        args.fail("--dt", "--t-end / --dt = " + number_text(t_end / dt_out) +
                              " output intervals, more than " + number_text(kMaxIntervals));
    const std::string scheme = args.text("--scheme", "euler");  // the user's word (messages, output)
    Scheme scheme_id = Scheme::Euler;
    if (!parse_scheme(scheme, scheme_id)) args.fail("--scheme", "'" + scheme + "' is not one of " + scheme_names());
    Precision precision = Precision::Double;
    if (!parse_precision(args.text("--precision", "double"), precision))
        args.fail("--precision", "'" + args.text("--precision", "") + "' is not double|float");
    const double corner_width = args.number("--corner-width", 0.25);
    if (!(corner_width > 0 && corner_width <= 1)) args.fail("--corner-width", "must be in (0, 1]");
#ifdef _OPENMP
    if (args.has("--threads"))
        omp_set_num_threads(static_cast<int>(args.integer("--threads", 1, 1, kMaxThreads)));
#else
    args.integer("--threads", 1, 1, kMaxThreads);  // checked even where it has no effect
#endif

    std::vector<std::pair<PatchSelector, PatchBc>> rules;
    for (const std::string& spec : args.all("--bc")) {
        PatchSelector p;
        PatchBc bc;
        std::string why;
        if (!parse_bc(spec, p, bc, why)) args.fail("--bc", why);
        const double t_bc = bc.type == IBD_BC_DIRICHLET ? bc.value : bc.t_inf;
        if (bc.type != IBD_BC_NEUMANN && !(t_bc >= 0))
            args.fail("--bc", "'" + spec + "': temperature " + number_text(t_bc) +
                                  " is not an absolute temperature (K, >= 0)");
        rules.emplace_back(p, bc);
    }
    const Reference ref = reference_for(args, shape, rules, mat);

    MemoryRun memory_run;
    memory_run.grid = n;
    memory_run.real_size = precision == Precision::Double ? sizeof(double) : sizeof(float);
    memory_run.scheme = scheme_id;
    const MemoryEstimate memory = estimate_memory(memory_run);
    if (const std::string why = check_fits(memory_run, "--grid " + std::to_string(n)); !why.empty()) {
        std::fprintf(stderr, "ERROR: %s\n", why.c_str());
        return 4;
    }

    MetricCache metrics;  // this run's: the one particle's metric and the tables derived from it
    auto solver = make_solver(metrics, shape, n, mat, Boundary::from_rules(n, rules, corner_width), precision,
                              conductivity.ratio);
    solver->set_parallel_inside(n >= 24);  // below that, thread start-up costs more than it saves
    solver->set_max_sweeps(args.integer("--max-sweeps", kDefaultMaxSweeps, 1, kDefaultMaxSweeps));
    solver->set_generation(generation_from(args));
    solver->set_properties(tables);  // before fill: the stored heat is rho V H(T) with --cp-table
    const double stop_above = args.has("--stop-above") ? args.temperature("--stop-above", 0)
                                                       : std::numeric_limits<double>::infinity();
    bool stopped = false;
    solver->fill(t0);

    std::vector<double> slice_times;
    if (args.has("--slice-times")) {
        if (!args.has("--slice")) args.fail("--slice-times", "needs --slice FILE");
        for (const std::string& part : split_list(args.text("--slice-times", ""))) {
            char* end = nullptr;
            const double v = std::strtod(part.c_str(), &end);
            if (part.empty() || *end != '\0' || !(v >= 0) || v > t_end)
                args.fail("--slice-times", "'" + part + "' is not a time in [0, --t-end]");
            slice_times.push_back(v);
        }
        std::sort(slice_times.begin(), slice_times.end());
    }
    std::size_t next_slice = 0;
    auto write_slices_due = [&](double now) {
        while (next_slice < slice_times.size() && slice_times[next_slice] <= now) {
            write_slice(args, slice_file(args.text("--slice", ""), next_slice), *solver, now);
            ++next_slice;
        }
    };

    const auto start = std::chrono::steady_clock::now();
    double t = 0;
    long steps = 0, sweeps = 0;
    double dt_used = 0;
    write_slices_due(0.0);
    long linear_iterations = 0, linear_recoveries = 0;
    double linear_rel_residual = 0;
    std::string recovery;  // what the implicit solves did to recover, if anything
    while (t < t_end) {
        double dt = std::min(dt_out, t_end - t);
        if (next_slice < slice_times.size()) dt = std::min(dt, slice_times[next_slice] - t);
        const AdvanceResult r = solver->advance(dt, scheme_id);
        steps += r.substeps;
        sweeps += r.sweeps;
        dt_used = r.dt_sub;
        linear_iterations += r.linear_iterations;
        linear_rel_residual = std::max(linear_rel_residual, r.linear_rel_residual);
        linear_recoveries += r.linear_recoveries;
        if (r.ok && r.linear_recoveries > 0) recovery = r.message;
        if (!r.ok && r.bad_cell < 0) {
            std::fprintf(stderr, "ERROR: %s at t = %g\n", r.message.c_str(), t);
            return 3;
        }
        if (!r.ok) {
            const Vec3 x = solver->cell_position(static_cast<std::size_t>(r.bad_cell));
            std::fprintf(stderr,
                         "ERROR: numerical instability: %s (body position %g %g %g) at step %ld, "
                         "t = %g\n",
                         r.message.c_str(), x[0], x[1], x[2], steps - r.substeps + r.bad_substep, t);
            return 3;
        }
        // Snap to t_end when only round-off is left (no extra tiny step, which would make an
        // implicit scheme build a new matrix).
        t = (dt == t_end - t || t_end - (t + dt) <= 1e-9 * dt) ? t_end : t + dt;
        write_slices_due(t);
        if (std::isfinite(stop_above) && solver->stats().max_T > stop_above) {
            stopped = true;
            break;
        }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    if (linear_recoveries > 0)
        std::fprintf(stderr, "note: %ld implicit solves recovered (last: %s)\n", linear_recoveries,
                     recovery.c_str());
    const Stats st = solver->stats();
    JsonObject out;
    out.add("center_T", st.center_T).add("mean_T", st.mean_T).add("min_T", st.min_T)
        .add("max_T", st.max_T).add("surface_T", st.surface_T).add("heat_rate_W", st.heat_rate_W)
        .add("energy_J", st.energy_J).add("energy_rel_drift", solver->energy_rel_drift())
        .add("steps", steps).add("sweeps", sweeps)
        .add("linear_iterations", linear_iterations).add("linear_rel_residual", linear_rel_residual)
        .add("linear_recoveries", linear_recoveries).add("dt", dt_used).add("dt_requested", dt_out)
        .add("dt_stable", solver->stable_dt()).add("wall_s", wall).add("scheme", scheme)
        .add("precision", precision == Precision::Double ? "double" : "float").add("grid", n)
        .add("t_end", t_end).add("cells", static_cast<long>(solver->cells()))
        .add("bytes_per_particle", static_cast<long>(solver->bytes()));
    {  // heat generated inside (docs/sources.md) and the body's size
        const double l = solver->scale();
        double area = 0;
        for (const double a : solver->metric().barea<double>()) area += a;
        out.add("generated_J", solver->ledger().generated_J).add("generated_W", solver->generated_rate())
            .add("volume_m3", solver->metric().total_volume() * l * l * l).add("surface_m2", area * l * l)
            .add("t_reached", t).add("stopped", stopped);
    }
    if (tables)  // the tables' sizes (docs/sources.md): 0 = the constant of --k / --cp
        out.add("k_table_entries", static_cast<long>(tables->k.size()))
            .add("cp_table_entries", static_cast<long>(tables->cp.size()));

    out.add("memory_estimate_bytes", memory.peak())
        .add("baseline_rss_bytes", static_cast<double>(baseline_rss))
        .add("peak_rss_bytes", static_cast<double>(peak_resident_memory_bytes()));

    if (ref.enabled) {
        const double alpha = mat.diffusivity(), radius = shape.a;
        const std::vector<double>& vol = solver->metric().volume();
        double max_err = 0, sq = 0, total = 0, ref_mean = 0;
        for (std::size_t c = 0; c < solver->cells(); ++c) {
            const Vec3 x = solver->cell_position(c);
            const double r = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
            const double exact = reference_value(ref, r, t_end, t0, alpha, radius);
            const double e = solver->value(c) - exact;
            max_err = std::max(max_err, std::fabs(e));
            sq += vol[c] * e * e;
            total += vol[c];
            ref_mean += vol[c] * exact;
        }
        const double ref_centre = reference_value(ref, 0.0, t_end, t0, alpha, radius);
        out.add("max_abs_err", max_err).add("l2_err", std::sqrt(sq / total))
            .add("ref_center_T", ref_centre).add("ref_mean_T", ref_mean / total)
            .add("center_err", st.center_T - ref_centre).add("mean_err", st.mean_T - ref_mean / total);
    }
    if (args.has("--vtk")) {
        std::string why;
        if (!io::write_fields(args.text("--vtk", ""), {{solver.get(), {}, 0}}, why)) {
            std::fprintf(stderr, "ERROR: --vtk: %s\n", why.c_str());
            return 1;
        }
    }
    if (args.has("--slice") && slice_times.empty())
        write_slice(args, args.text("--slice", ""), *solver, t_end);
    if (args.has("--json")) {
        std::printf("%s\n", out.str().c_str());
    } else {
        std::printf("ibd-solo: grid %d, %s, %s, t = %g: %ld steps (dt %.4g, stable %.4g), %.3f s\n",
                    n, scheme.c_str(), precision == Precision::Double ? "double" : "float", t_end,
                    steps, dt_used, solver->stable_dt(), wall);
        std::printf("  T centre %.10g  mean %.10g  min %.10g  max %.10g  energy drift %.3g\n",
                    st.center_T, st.mean_T, st.min_T, st.max_T, solver->energy_rel_drift());
        std::printf("  %s\n", out.str().c_str());
    }
    return 0;
}

// Memory that runs out after the estimate said it fits (other processes, limits the estimate
// cannot see) ends with a message, not an abort.
int main(int argc, char** argv) {
    return ibd::cli::report_errors("the grid and scheme need", [&] { return run_solo(argc, argv); });
}
