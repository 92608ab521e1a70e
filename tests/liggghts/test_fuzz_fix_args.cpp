// Deterministic fuzz of the fix ibd/superquadric argument parser (liggghts/fix_args.hpp): 2 x 10^4
// generated argument lists -- numbers at the limits, NaN/inf, huge integers, missing values,
// repeated keywords, words of other keywords -- each must end in success or an error string
// that names a keyword, never a crash or an exception; and a success must be a configuration
// the fix can run (the invariants below), not a value that slipped through.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "ibd/contact.hpp"
#include "splitmix.hpp"
#include "ibd/integrator.hpp"
#include "liggghts/fix_args.hpp"

using ibd::lig::FixConfig;

namespace {

using Rng = ibd::test::SplitMix;

const std::vector<std::string> kKeywords = {
    "grid", "shape", "initial_temperature", "every", "scheme", "precision", "shape_units",
    "orientation", "surface_temperature", "surface_flux", "convection", "vtk_every",
    "vtk_prefix", "density", "corner_width", "contact_model", "contact_area", "wall_temperature",
    "backend", "device", "swap_memory", "backend_option", "skip", "skip_tolerance", "lumped_biot", "contact_reuse",
    "area_correction"};

// Numbers at and beyond every limit the parser has, and words that are almost numbers.
const std::vector<std::string> kNumbers = {
    "0", "-0", "1", "-1", "2", "3", "4", "5", "6", "1.5", "2.0", "0.25", "1e-3", "300", "1023", "1024", "1025",
    "2147483647", "2147483648", "-2147483648", "-2147483649", "4294967295", "4294967296", "4294967297",
    "9223372036854775807", "9223372036854775808", "-9223372036854775809", "99999999999999999999999",
    "1e308", "1.7976931348623157e308", "1e309", "-1e309", "1e-320", "4.9e-324", "2.2250738585072014e-308",
    "nan", "NaN", "-nan", "nan(1)", "inf", "-inf", "infinity", "INF", "0x10", "0x1p3", "1e", "1e+", ".", "-",
    "+", "+1", "1.", ".5", "3abc", "1,5", " 1", "1 ", "0b11", "08", "1e5000", "-1e-5000"};

// Words that are values of some keyword (valid somewhere), and plain junk.
const std::vector<std::string> kWords = {
    "", " ", "\t", "all", "+x", "-x", "+y", "-y", "+z", "-z", "corners", "rest", "hot", "region_1",
    "bad-region", "random", "fixed", "double", "float", "absolute", "radius", "mass", "atom", "yes", "no",
    "cpu", "opencl", "euler", "auto", "rk4", "none", "slab_pointsource", "liggghts", "hertz", "overlap",
    "adiabatic", "property/atom", "h", "Tinf", "v_", "v_T0", "v_a b", "*", "1*2", "wall1", "0:0", "\xc3\xa9",
    std::string(1000, 'x'), std::string(1, '\0')};

std::string value(Rng& rng) {
    const std::size_t k = rng.below(10);
    if (k < 6) return rng.pick(kNumbers);
    if (k < 9) return rng.pick(kWords);
    return rng.pick(kKeywords);
}

// A list the parser accepts, to mutate from.
std::vector<std::string> valid_base(Rng& rng) {
    std::vector<std::vector<std::string>> extras = {
        {"every", "5"}, {"scheme", "euler"}, {"precision", "float"}, {"shape_units", "radius"},
        {"orientation", "random", "4711"}, {"orientation", "fixed", "1", "0", "0", "0"},
        {"surface_temperature", "+x", "350"}, {"surface_flux", "hot", "2e4"}, {"convection", "50", "290"},
        {"convection", "property/atom", "h", "Tinf"}, {"vtk_every", "10", "vtk_prefix", "out/f"},
        {"density", "atom"}, {"corner_width", "0.5"}, {"contact_model", "slab_pointsource"},
        {"contact_area", "overlap"}, {"skip", "no"}, {"skip_tolerance", "1e-6"}, {"lumped_biot", "0.1"}, {"contact_reuse", "0.05"},
        {"shape", "2", "1", "1", "1", "3", "2"}, {"backend", "cpu"}};
    std::vector<std::string> w = {"grid", "6", "shape", "1", "1e-3", "8e-4", "7e-4", "3", "initial_temperature",
                                  rng.below(2) ? "300" : "v_T0"};
    for (std::size_t n = rng.below(6); n > 0; --n) {
        const std::vector<std::string>& e = rng.pick(extras);
        w.insert(w.end(), e.begin(), e.end());
    }
    return w;
}

void mutate(std::vector<std::string>& w, Rng& rng) {
    const std::size_t at = w.empty() ? 0 : rng.below(w.size());
    switch (rng.below(7)) {
    case 0: if (!w.empty()) w[at] = value(rng); break;                       // a value replaced
    case 1: if (!w.empty()) w.erase(w.begin() + static_cast<long>(at)); break; // a word missing
    case 2: w.insert(w.begin() + static_cast<long>(at), value(rng)); break;   // a word too many
    case 3: w.insert(w.begin() + static_cast<long>(at), rng.pick(kKeywords)); break;
    case 4: {                                                                 // a keyword repeated
        std::vector<std::string> copy(w.begin() + static_cast<long>(at),
                                      w.begin() + static_cast<long>(std::min(w.size(), at + 1 + rng.below(6))));
        w.insert(w.end(), copy.begin(), copy.end());
        break;
    }
    case 5: w.resize(at); break;                                              // cut short
    default: w.push_back(rng.pick(kKeywords)); w.push_back(value(rng)); break;
    }
}

// Random keyword groups, a value from anywhere after each keyword.
std::vector<std::string> random_list(Rng& rng) {
    std::vector<std::string> w;
    for (std::size_t g = rng.below(9); g > 0; --g) {
        w.push_back(rng.pick(kKeywords));
        for (std::size_t v = rng.below(7); v > 0; --v) w.push_back(value(rng));
    }
    return w;
}

// What a successful parse promises the fix. Empty when it holds, else what broke.
std::string broken_promise(const FixConfig& c, int ntypes) {
    if (c.grid < 4 || c.grid > 1024) return "grid " + std::to_string(c.grid);
    if (c.every < 1) return "every " + std::to_string(c.every);
    if (c.vtk_every < 0 || (c.vtk_every > 0) == c.vtk_prefix.empty()) return "vtk_every " + std::to_string(c.vtk_every);
    if (c.shapes.empty()) return "no shape";
    for (const auto& [type, s] : c.shapes)
        if (type < 1 || type > ntypes || !s.validate().empty()) return "shape of type " + std::to_string(type);
    if (c.t0_variable.empty() && !std::isfinite(c.t0)) return "initial temperature";
    if (!ibd::find_scheme(c.scheme)) return "scheme '" + c.scheme + "'";
    if (!(c.corner_width > 0 && c.corner_width <= 1)) return "corner_width";
    double norm = 0;
    for (double q : c.q_fixed) norm += q * q;
    if (!(std::fabs(norm - 1) < 1e-12)) return "fixed quaternion";
    if (c.orientation_random && c.seed < 1) return "seed";
    if (c.rules.size() != c.rule_regions.size() || c.convection_rule >= static_cast<int>(c.rules.size()))
        return "boundary rules";
    if (!ibd::make_contact_model(c.contact_model)) return "contact_model '" + c.contact_model + "'";
    if (!c.economy.validate().empty()) return "economy: " + c.economy.validate();
    for (const auto& [id, t] : c.wall_temperatures)
        if (!(t > 0) && t != ibd::lig::kAdiabaticWall) return "wall temperature of " + id;
    if (c.backend != "cpu" && c.backend != "opencl") return "backend";
    return "";
}

}  // namespace

TEST(FuzzFixArgs, EveryListEndsInSuccessOrAnError) {
    Rng rng{0x1BD};
    const int ntypes_choice[] = {1, 2, 3, 1000, 2147483647};
    long ok = 0, errors = 0;
    const long lists = 20000;
    for (long n = 0; n < lists; ++n) {
        std::vector<std::string> w;
        if (rng.below(5) < 3) {  // a valid list with 0..2 mutations
            w = valid_base(rng);
            for (std::size_t m = rng.below(3); m > 0; --m) mutate(w, rng);
        } else {
            w = random_list(rng);
        }
        const int ntypes = ntypes_choice[rng.below(5)];
        FixConfig cfg;
        cfg.shapes_from_atoms = rng.below(8) == 0;
        std::string why;
        try {
            why = ibd::lig::parse_fix_args(w, ntypes, cfg);
        } catch (const std::exception& e) {
            ADD_FAILURE() << "list " << n << " threw " << e.what();
            continue;
        }
        std::string joined;
        for (const std::string& s : w) joined += "'" + s.substr(0, 40) + "' ";
        if (!why.empty()) {
            ++errors;
            EXPECT_NE(why.find("keyword"), std::string::npos) << "list " << n << ": " << joined << "-> " << why;
            continue;
        }
        ++ok;
        if (cfg.shapes_from_atoms) continue;  // shapes come from the atoms
        EXPECT_EQ(broken_promise(cfg, ntypes), "") << "list " << n << ": " << joined;
    }
    std::printf("fix argument lists: %ld, accepted %ld, refused with an error %ld\n", lists, ok, errors);
    EXPECT_GT(ok, 1000);  // the generator reaches the accepting paths, not only the first error
    EXPECT_GT(errors, 10000);
}

// The limits one by one: each is refused with a message naming its keyword.
TEST(FuzzFixArgs, LimitsAreRefusedByName) {
    const std::string base = "grid 6 shape 1 1e-3 1e-3 1e-3 2 initial_temperature 300 ";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"every 4294967296", "every"}, {"every 2147483648", "every"}, {"every 9223372036854775808", "every"},
        {"every -1", "every"}, {"vtk_every 4294967296 vtk_prefix x", "vtk_every"},
        {"grid 99999999999999999999", "grid"}, {"grid 1e3", "grid"}, {"grid nan", "grid"},
        {"corner_width nan", "corner_width"}, {"corner_width inf", "corner_width"},
        {"skip_tolerance nan", "skip_tolerance"}, {"lumped_biot -inf", "lumped_biot"},
        {"convection nan 300", "convection"}, {"convection 1e309 300", "convection"},
        {"surface_temperature all inf", "surface_temperature"}, {"initial_temperature nan", "initial_temperature"},
        {"orientation fixed 0 0 0 0", "orientation"}, {"orientation fixed 1e200 1e200 0 0", "orientation"},
        {"orientation random 0", "orientation"}, {"shape 1 1e-3 1e-3 1e-3 1e309", "shape"},
        {"shape 2147483648 1 1 1 2", "shape"}, {"shape 4294967297 1 1 1 2", "shape"},
        {"wall_temperature w nan", "wall_temperature"}};
    for (const auto& [extra, key] : cases) {
        FixConfig cfg;
        std::vector<std::string> w;
        std::string text = base + extra, word;
        for (std::size_t i = 0; i <= text.size(); ++i)
            if (i == text.size() || text[i] == ' ') {
                if (!word.empty()) w.push_back(word);
                word.clear();
            } else {
                word += text[i];
            }
        const std::string why = ibd::lig::parse_fix_args(w, 2, cfg);
        EXPECT_NE(why.find("keyword '" + key + "'"), std::string::npos) << extra << " -> '" << why << "'";
    }
}

// A long run of numbers that split into shape groups of 5 and of 6 in many ways, ending in a
// word that is no number: the parser must decide in time linear in the words (a search over
// both group lengths would try ~1.3^N splits and never finish) and name the keyword.
TEST(FuzzFixArgs, LongShapeRunEndingInABadWordIsRefused) {
    for (std::size_t count : {std::size_t{120}, std::size_t{1000}}) {
        std::vector<std::string> w = {"grid", "6", "initial_temperature", "300", "shape"};
        for (std::size_t i = 0; i < count; ++i) w.push_back("2");  // type 2, a = b = c = 2, m = n2 = 2
        w.push_back("bad");
        FixConfig cfg;
        const std::string why = ibd::lig::parse_fix_args(w, 2, cfg);
        EXPECT_NE(why.find("keyword 'shape'"), std::string::npos) << count << " -> '" << why << "'";
        EXPECT_NE(why.find("'bad'"), std::string::npos) << count << " -> '" << why << "'";
    }
}
