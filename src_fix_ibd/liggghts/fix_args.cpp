#include "liggghts/fix_args.hpp"

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

#include "ibd/anisotropy.hpp"
#include "ibd/contact.hpp"
#include "ibd/error_estimate.hpp"
#include "ibd/integrator.hpp"

namespace ibd::lig {

namespace {

const std::set<std::string> kKeywords = {
    "grid", "shape", "initial_temperature", "every", "scheme", "precision", "shape_units",
    "orientation", "surface_temperature", "surface_flux", "convection", "vtk_every",
    "vtk_prefix", "density", "corner_width", "contact_model", "contact_area", "wall_temperature",
    "backend", "device", "swap_memory", "backend_option", "skip", "skip_tolerance", "lumped_biot",
    "area_correction", "heat_generation", "conductivity_tensor", "stop_above", "contact_reuse",
    "k_table", "cp_table",
    "error_estimate"};

constexpr long kMaxGrid = 1024;  // n^3 < 2^31: the kernels index cells with int

bool to_number(const std::string& s, double& out) {
    if (s.empty()) return false;
    char* end = nullptr;
    out = std::strtod(s.c_str(), &end);
    return *end == '\0' && std::isfinite(out);
}

// Temperatures are absolute (units si: kelvin): a value below 0 K is a mistake in the deck.
bool is_temperature(double t) { return std::isfinite(t) && t >= 0; }

std::string not_temperature(const std::string& key, const std::string& word) {
    return "keyword '" + key + "': '" + word + "' is not an absolute temperature (K, >= 0)";
}

bool to_integer(const std::string& s, long& out) {
    if (s.empty()) return false;
    char* end = nullptr;
    out = std::strtol(s.c_str(), &end, 10);
    return *end == '\0';
}

// Reads the words after a keyword, one at a time, with messages that name the keyword.
class Cursor {
public:
    explicit Cursor(const std::vector<std::string>& a) : a_(a) {}
    bool done() const { return i_ >= a_.size(); }
    const std::string& peek() const { return a_[i_]; }
    std::string next() { return a_[i_++]; }
    const std::string& last() const { return a_[i_ - 1]; }
    bool has_value() const { return i_ < a_.size() && !kKeywords.count(a_[i_]); }
    // The words from here up to the next keyword.
    std::vector<std::string> values_ahead() const {
        std::size_t j = i_;
        while (j < a_.size() && !kKeywords.count(a_[j])) ++j;
        return {a_.begin() + static_cast<long>(i_), a_.begin() + static_cast<long>(j)};
    }

    // Value of `key` (what = its meaning, for the message); sets err when missing.
    bool word(const std::string& key, const std::string& what, std::string& out) {
        if (!has_value()) return fail("keyword '" + key + "' is missing its value (" + what + ")");
        out = next();
        return true;
    }
    bool number(const std::string& key, const std::string& what, double& out) {
        std::string w;
        if (!word(key, what, w)) return false;
        if (!to_number(w, out))
            return fail("keyword '" + key + "': '" + w + "' is not a number (" + what + ")");
        return true;
    }
    bool integer(const std::string& key, const std::string& what, long lo, long& out) {
        std::string w;
        if (!word(key, what, w)) return false;
        if (!to_integer(w, out) || out < lo)
            return fail("keyword '" + key + "': '" + w + "' is not an integer >= " +
                        std::to_string(lo) + " (" + what + ")");
        if (out > INT_MAX)  // every, vtk_every are ints: 2^32 would wrap to 0 (a division by zero)
            return fail("keyword '" + key + "': '" + w + "' is larger than " + std::to_string(INT_MAX) +
                        " (" + what + ")");
        return true;
    }
    bool fail(const std::string& msg) {
        if (error.empty()) error = msg;
        return false;
    }
    std::string error;

private:
    const std::vector<std::string>& a_;
    std::size_t i_ = 0;
};

// Whether words[from, from + len) is a valid shape group TYPE a b c n1 [n2] (len 5 or 6).
bool shape_group(const std::vector<std::string>& words, std::size_t from, std::size_t len, int ntypes) {
    long type = 0;
    double v[5] = {0, 0, 0, 0, 0};
    if (from + len > words.size() || !to_integer(words[from], type) || type < 1 || type > ntypes) return false;
    for (std::size_t i = 1; i < len; ++i)
        if (!to_number(words[from + i], v[i - 1])) return false;
    return Shape{v[0], v[1], v[2], v[3], v[4]}.validate().empty() && (len == 5 || v[4] >= 2);
}

// Whether words[from, end) splits into whole shape groups. Decided from the end backwards
// (splits[i]: words[i, end) splits), so each start is tried once: linear in the word count,
// where trying both group lengths recursively would be exponential (a long run of numbers
// ending in a bad word).
bool shape_groups(const std::vector<std::string>& words, std::size_t from, int ntypes) {
    const std::size_t end = words.size();
    if (from >= end) return from == end;
    std::vector<char> splits(end + 1, 0);
    splits[end] = 1;
    for (std::size_t i = end; i-- > from;)
        for (std::size_t len : {std::size_t{5}, std::size_t{6}})
            if (i + len <= end && splits[i + len] && shape_group(words, i, len, ntypes)) {
                splits[i] = 1;
                break;
            }
    return splits[from] != 0;
}

// After TYPE a b c n1: is the next word n2? Only when it is a number that does not start the next
// group: the words up to the next keyword must split into groups after it and not without it.
bool shape_n2_follows(const Cursor& c, int ntypes, std::string& ambiguity) {
    const std::vector<std::string> rest = c.values_ahead();
    double unused = 0;
    if (rest.empty() || !to_number(rest[0], unused) || !shape_groups(rest, 1, ntypes)) return false;
    if (shape_groups(rest, 0, ntypes))
        ambiguity = "keyword 'shape': '" + rest[0] +
                    "' may be n2 or the next atom type; give each two-exponent type its own 'shape' keyword";
    return ambiguity.empty();
}

bool parse_shape(Cursor& c, int ntypes, FixConfig& cfg) {
    if (!c.has_value()) return c.fail("keyword 'shape' is missing its value (TYPE a b c m)");
    while (c.has_value()) {
        long type = 0;
        if (!c.integer("shape", "atom type", 1, type)) return false;
        if (type > ntypes)
            return c.fail("keyword 'shape': atom type " + std::to_string(type) + " > ntypes " +
                          std::to_string(ntypes));
        Shape s;
        if (!c.number("shape", "semi-axis a", s.a) || !c.number("shape", "semi-axis b", s.b) ||
            !c.number("shape", "semi-axis c", s.c) || !c.number("shape", "sharpness m", s.m))
            return false;
        std::string ambiguity;
        if (shape_n2_follows(c, ntypes, ambiguity)) {  // TYPE a b c n1 n2 (LIGGGHTS blockiness)
            if (!c.number("shape", "sharpness n2", s.n2)) return false;
            for (const auto& [what, value] : {std::pair{"n1", s.m}, std::pair{"n2", s.n2}})
                if (const std::string bad = validate_sharpness(what, value); !bad.empty())
                    return c.fail("keyword 'shape' (type " + std::to_string(type) + "): " + bad);
        }
        if (!ambiguity.empty()) return c.fail(ambiguity);
        if (const std::string bad = s.validate(); !bad.empty())
            return c.fail("keyword 'shape' (type " + std::to_string(type) + "): " + bad);
        cfg.shapes[static_cast<int>(type)] = s;
    }
    return true;
}

// wall_temperature FIXID T|adiabatic: a fix wall/gran (primitive or mesh) held at T kelvin, or
// declared adiabatic (a mesh wall without `temperature` must be one or the other).
bool parse_wall_temperature(Cursor& c, FixConfig& cfg) {
    std::string id, value;
    if (!c.word("wall_temperature", "FIXID of a fix wall/gran", id) ||
        !c.word("wall_temperature", "wall temperature K or 'adiabatic'", value))
        return false;
    double t = kAdiabaticWall;
    if (value != "adiabatic" && !to_number(value, t))
        return c.fail("keyword 'wall_temperature': '" + value + "' is neither a temperature (K) nor 'adiabatic'");
    if (value != "adiabatic" && !(t > 0))
        return c.fail("keyword 'wall_temperature': wall '" + id + "' temperature " + value + " must be > 0 K");
    for (const auto& [other, unused] : cfg.wall_temperatures)
        if (other == id) return c.fail("keyword 'wall_temperature': wall '" + id + "' is given twice");
    cfg.wall_temperatures.emplace_back(id, t);
    return true;
}

bool parse_initial(Cursor& c, FixConfig& cfg) {
    std::string w;
    if (!c.word("initial_temperature", "T0 or v_name", w)) return false;
    if (w.rfind("v_", 0) == 0 && w.size() > 2) {
        cfg.t0_variable = w.substr(2);
        return true;
    }
    if (!to_number(w, cfg.t0))
        return c.fail("keyword 'initial_temperature': '" + w + "' is neither a number nor v_name");
    if (!is_temperature(cfg.t0)) return c.fail(not_temperature("initial_temperature", w));
    return true;
}

bool parse_orientation(Cursor& c, FixConfig& cfg) {
    std::string w;
    if (!c.word("orientation", "random SEED or fixed qw qx qy qz", w)) return false;
    if (w == "random") {
        cfg.orientation_random = true;
        return c.integer("orientation", "random seed", 1, cfg.seed);
    }
    if (w != "fixed") return c.fail("keyword 'orientation': '" + w + "' is not random|fixed");
    cfg.orientation_random = false;
    double norm = 0;
    for (double& q : cfg.q_fixed) {
        if (!c.number("orientation", "fixed qw qx qy qz", q)) return false;
        norm += q * q;
    }
    if (!(norm > 0)) return c.fail("keyword 'orientation': fixed quaternion has zero length");
    if (!std::isfinite(norm)) return c.fail("keyword 'orientation': fixed quaternion is too long (its length overflows)");
    for (double& q : cfg.q_fixed) q /= std::sqrt(norm);
    return true;
}

bool is_identifier(const std::string& w) {
    return !w.empty() && std::all_of(w.begin(), w.end(), [](char ch) {
        return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
    });
}

// PATCH (body-frame face set) or the ID of a LIGGGHTS region (checked by the fix).
bool parse_where(Cursor& c, const std::string& key, PatchSelector& p, std::string& region) {
    std::string w;
    if (!c.word(key, "PATCH (all|+x|-x|+y|-y|+z|-z|corners|rest) or region ID", w)) return false;
    region.clear();
    if (parse_patch(w, p)) return true;
    if (!is_identifier(w))
        return c.fail("keyword '" + key + "': '" + w +
                      "' is neither a patch (all|+x|-x|+y|-y|+z|-z|corners|rest) nor a region ID");
    p = PatchSelector::All;
    region = w;
    return true;
}

void add_rule(FixConfig& cfg, PatchSelector p, const PatchBc& bc, const std::string& region = "") {
    cfg.rules.emplace_back(p, bc);
    cfg.rule_regions.push_back(region);
}

bool parse_surface(Cursor& c, const std::string& key, FixConfig& cfg) {
    PatchSelector p;
    std::string region;
    double v = 0;
    if (!parse_where(c, key, p, region)) return false;
    if (!c.number(key, key == "surface_flux" ? "flux W/m^2 into the body" : "temperature K", v))
        return false;
    if (key == "surface_temperature" && !is_temperature(v)) return c.fail(not_temperature(key, c.last()));
    add_rule(cfg, p, key == "surface_flux" ? PatchBc::neumann(v) : PatchBc::dirichlet(v), region);
    return true;
}

// convection h T_inf | convection property/atom HFIX TFIX: Robin on faces no earlier rule took.
bool parse_convection(Cursor& c, FixConfig& cfg) {
    if (c.has_value() && c.peek() == "property/atom") {
        c.next();
        if (!c.word("convection", "fix property/atom name of h", cfg.h_property) ||
            !c.word("convection", "fix property/atom name of T_inf", cfg.tinf_property))
            return false;
        cfg.convection_rule = static_cast<int>(cfg.rules.size());
        add_rule(cfg, PatchSelector::Rest, PatchBc::robin(0, 0));
        return true;
    }
    double h = 0, tinf = 0;
    if (!c.number("convection", "h W/(m^2 K)", h) || !c.number("convection", "T_inf K", tinf))
        return false;
    if (h < 0) return c.fail("keyword 'convection': h = " + std::to_string(h) + " must be >= 0");
    if (!is_temperature(tinf)) return c.fail(not_temperature("convection", c.last()));
    add_rule(cfg, PatchSelector::Rest, PatchBc::robin(h, tinf));
    return true;
}

bool parse_choice(Cursor& c, const std::string& key, const std::vector<std::string>& options,
                  int& index) {
    std::string w, all;
    for (const std::string& o : options) all += (all.empty() ? "" : "|") + o;
    if (!c.word(key, all, w)) return false;
    for (std::size_t i = 0; i < options.size(); ++i)
        if (w == options[i]) {
            index = static_cast<int>(i);
            return true;
        }
    return c.fail("keyword '" + key + "': '" + w + "' is not " + all);
}

// heat_generation TYPE constant QVOL | TYPE arrhenius Q A E | TYPE total v_name (docs/sources.md);
// TYPE is an atom type or * (every type); repeated keywords add up (a constant, an Arrhenius and a
// variable part per type).
bool parse_heat_generation(Cursor& c, int ntypes, FixConfig& cfg) {
    const std::string key = "heat_generation";
    std::string type_word, kind;
    if (!c.word(key, "atom type or *", type_word)) return false;
    long type = 0;
    if (type_word != "*" && (!to_integer(type_word, type) || type < 1 || type > ntypes))
        return c.fail("keyword 'heat_generation': '" + type_word + "' is not an atom type in 1.." +
                      std::to_string(ntypes) + " or *");
    if (!c.word(key, "constant QVOL, arrhenius Q A E or total v_name", kind)) return false;
    HeatGeneration add;
    std::string variable;
    if (kind == "total") {
        if (!c.word(key, "v_name (an atom-style variable, W per particle)", variable)) return false;
        if (variable.size() < 3 || variable.compare(0, 2, "v_") != 0)
            return c.fail("keyword 'heat_generation': total '" + variable + "' is not v_name");
        variable.erase(0, 2);
    } else if (kind == "constant") {
        if (!c.number(key, "QVOL W/m^3", add.q_vol)) return false;
    } else if (kind == "arrhenius") {
        if (!c.number(key, "Q J/kg", add.arrhenius_Q) || !c.number(key, "A 1/s", add.arrhenius_A) ||
            !c.number(key, "E J/mol", add.arrhenius_E))
            return false;
        for (const auto& [what, v] : {std::pair{"Q", add.arrhenius_Q}, std::pair{"A", add.arrhenius_A},
                                      std::pair{"E", add.arrhenius_E}})
            if (!(v >= 0))
                return c.fail("keyword 'heat_generation': arrhenius " + std::string(what) + " = " +
                              std::to_string(v) + " must be >= 0");
    } else {
        return c.fail("keyword 'heat_generation': '" + kind + "' is not constant|arrhenius|total");
    }
    for (long t = type_word == "*" ? 1 : type; t <= (type_word == "*" ? ntypes : type); ++t) {
        if (kind == "total") {
            if (!cfg.generation_variables.emplace(static_cast<int>(t), variable).second)
                return c.fail("keyword 'heat_generation': type " + std::to_string(t) +
                              " has two total variables (one per type)");
            continue;
        }
        HeatGeneration& g = cfg.generation[static_cast<int>(t)];
        g.q_vol += add.q_vol;
        if (kind == "arrhenius") {
            if (g.arrhenius())
                return c.fail("keyword 'heat_generation': type " + std::to_string(t) +
                              " has two arrhenius rates (one per type)");
            g.arrhenius_Q = add.arrhenius_Q;
            g.arrhenius_A = add.arrhenius_A;
            g.arrhenius_E = add.arrhenius_E;
        }
    }
    return true;
}

// conductivity_tensor TYPE K11 K22 K33 K12 K13 K23 (W/(m K), body frame; docs/sources.md).
bool parse_conductivity_tensor(Cursor& c, int ntypes, FixConfig& cfg) {
    const std::string key = "conductivity_tensor";
    std::string type_word;
    if (!c.word(key, "atom type or *", type_word)) return false;
    long type = 0;
    if (type_word != "*" && (!to_integer(type_word, type) || type < 1 || type > ntypes))
        return c.fail("keyword 'conductivity_tensor': '" + type_word + "' is not an atom type in 1.." +
                      std::to_string(ntypes) + " or *");
    double v[6];
    const char* names[6] = {"K11", "K22", "K33", "K12", "K13", "K23"};
    for (int i = 0; i < 6; ++i)
        if (!c.number(key, std::string(names[i]) + " W/(m K)", v[i])) return false;
    const Mat3 k = {{{v[0], v[3], v[4]}, {v[3], v[1], v[5]}, {v[4], v[5], v[2]}}};
    ConductivityTensor split;
    if (const std::string bad = split_conductivity(k, split); !bad.empty())
        return c.fail("keyword 'conductivity_tensor' (type " + type_word + "): " + bad);
    for (long t = type_word == "*" ? 1 : type; t <= (type_word == "*" ? ntypes : type); ++t)
        cfg.conductivity_tensors[static_cast<int>(t)] = k;
    return true;
}

// k_table TYPE N T1 k1 ... TN kN | cp_table TYPE N T1 c1 ... (docs/sources.md,
// "Temperature-dependent properties"): piecewise linear, constant outside the table.
constexpr long kMaxTableEntries = 10000;

bool parse_property_table(Cursor& c, const std::string& key, int ntypes, FixConfig& cfg) {
    const bool is_k = key == "k_table";
    std::string type_word;
    if (!c.word(key, "atom type or *", type_word)) return false;
    long type = 0;
    if (type_word != "*" && (!to_integer(type_word, type) || type < 1 || type > ntypes))
        return c.fail("keyword '" + key + "': '" + type_word + "' is not an atom type in 1.." +
                      std::to_string(ntypes) + " or *");
    long entries = 0;
    if (!c.integer(key, "N, the number of temperature:value pairs", 1, entries)) return false;
    if (entries > kMaxTableEntries)
        return c.fail("keyword '" + key + "': N = " + std::to_string(entries) + " is more than " +
                      std::to_string(kMaxTableEntries) + " entries");
    std::vector<double> t(static_cast<std::size_t>(entries)), v(t.size());
    const std::string unit = is_k ? "k W/(m K)" : "c_p J/(kg K)";
    for (std::size_t i = 0; i < t.size(); ++i)
        if (!c.number(key, "T" + std::to_string(i + 1) + " K", t[i]) ||
            !c.number(key, unit + " at T" + std::to_string(i + 1), v[i]))
            return false;
    PropertyTable table;
    if (const std::string bad = PropertyTable::build(is_k ? "k" : "c_p", t, v, table); !bad.empty())
        return c.fail("keyword '" + key + "' (type " + type_word + "): " + bad);
    for (long ty = type_word == "*" ? 1 : type; ty <= (type_word == "*" ? ntypes : type); ++ty) {
        std::shared_ptr<PropertyTables>& p = cfg.property_tables[static_cast<int>(ty)];
        if (!p) p = std::make_shared<PropertyTables>();
        (is_k ? p->k : p->cp) = table;
    }
    return true;
}

// error_estimate every N [sample S] ('every' is also a keyword of its own, so it is read here).
constexpr long kMaxEstimateSample = 1000000;

bool parse_error_estimate(Cursor& c, FixConfig& cfg) {
    if (c.done()) return c.fail("keyword 'error_estimate' is missing its value (every N [sample S])");
    if (c.peek() != "every")
        return c.fail("keyword 'error_estimate': '" + c.peek() + "' is not 'every' (error_estimate every N [sample S])");
    c.next();
    long v = 0;
    if (!c.integer("error_estimate every", "thermal steps between estimates", 1, v)) return false;
    cfg.estimate_every = static_cast<int>(v);
    if (c.done() || c.peek() != "sample") return true;
    c.next();
    if (!c.integer("error_estimate sample", "particles estimated, 1 to 1000000", 1, v)) return false;
    if (v > kMaxEstimateSample)
        return c.fail("keyword 'error_estimate sample': '" + c.last() + "' is larger than " +
                      std::to_string(kMaxEstimateSample) + " (particles estimated)");
    cfg.estimate_sample = static_cast<int>(v);
    return true;
}

bool parse_keyword(Cursor& c, const std::string& key, int ntypes, FixConfig& cfg) {
    long v = 0;
    int choice = 0;
    if (key == "grid") {
        if (!c.integer("grid", "cells per direction", 4, v)) return false;
        if (v > kMaxGrid)
            return c.fail("keyword 'grid': '" + c.last() + "' is larger than " + std::to_string(kMaxGrid) +
                          " (cell indices are 32-bit)");
        cfg.grid = static_cast<int>(v);
    } else if (key == "shape") {
        return parse_shape(c, ntypes, cfg);
    } else if (key == "initial_temperature") {
        return parse_initial(c, cfg);
    } else if (key == "every") {
        if (!c.integer("every", "DEM steps per thermal step", 1, v)) return false;
        cfg.every = static_cast<int>(v);
    } else if (key == "scheme") {
        if (!c.word("scheme", scheme_names(), cfg.scheme)) return false;
        if (!find_scheme(cfg.scheme))
            return c.fail("keyword 'scheme': '" + cfg.scheme + "' is not " + scheme_names());
    } else if (key == "precision") {
        if (!parse_choice(c, key, {"double", "float"}, choice)) return false;
        cfg.precision = choice == 0 ? Precision::Double : Precision::Float;
    } else if (key == "shape_units") {
        if (!parse_choice(c, key, {"absolute", "radius"}, choice)) return false;
        cfg.shape_units = choice == 0 ? ShapeUnits::Absolute : ShapeUnits::Radius;
    } else if (key == "density") {
        if (!parse_choice(c, key, {"mass", "atom"}, choice)) return false;
        cfg.density = choice == 0 ? DensitySource::Mass : DensitySource::Atom;
    } else if (key == "orientation") {
        return parse_orientation(c, cfg);
    } else if (key == "surface_temperature" || key == "surface_flux") {
        return parse_surface(c, key, cfg);
    } else if (key == "convection") {
        return parse_convection(c, cfg);
    } else if (key == "corner_width") {
        if (!c.number("corner_width", "fraction in (0, 1]", cfg.corner_width)) return false;
        if (!(cfg.corner_width > 0 && cfg.corner_width <= 1))
            return c.fail("keyword 'corner_width': must be in (0, 1]");
    } else if (key == "vtk_every") {
        if (!c.integer("vtk_every", "steps between VTK files", 1, v)) return false;
        cfg.vtk_every = static_cast<int>(v);
    } else if (key == "vtk_prefix") {
        return c.word("vtk_prefix", "path prefix", cfg.vtk_prefix);
    } else if (key == "contact_model") {
        if (!c.word("contact_model", contact_model_names(), cfg.contact_model)) return false;
        if (!make_contact_model(cfg.contact_model))
            return c.fail("keyword 'contact_model': '" + cfg.contact_model + "' is not " + contact_model_names());
    } else if (key == "contact_area") {
        if (!parse_choice(c, key, {"hertz", "overlap"}, choice)) return false;
        cfg.contact_area = choice == 0 ? ContactArea::Hertz : ContactArea::Overlap;
    } else if (key == "area_correction") {
        if (!parse_choice(c, key, {"yes", "no"}, choice)) return false;
        cfg.area_correction = choice == 0;
    } else if (key == "wall_temperature") {
        return parse_wall_temperature(c, cfg);
    } else if (key == "heat_generation") {
        return parse_heat_generation(c, ntypes, cfg);
    } else if (key == "conductivity_tensor") {
        return parse_conductivity_tensor(c, ntypes, cfg);
    } else if (key == "k_table" || key == "cp_table") {
        return parse_property_table(c, key, ntypes, cfg);
    } else if (key == "error_estimate") {
        return parse_error_estimate(c, cfg);
    } else if (key == "backend") {
        if (!parse_choice(c, key, {"cpu", "opencl"}, choice)) return false;
        cfg.backend = choice == 0 ? "cpu" : "opencl";
    } else if (key == "device" || key == "swap_memory") {
        std::string value;
        if (!c.word(key, key == "device" ? "platform:device index or name" : "bytes", value)) return false;
        cfg.backend_options.emplace_back(key, value);
    } else if (key == "skip") {
        if (!parse_choice(c, key, {"yes", "no"}, choice)) return false;
        cfg.economy.skip = choice == 0;
    } else if (key == "skip_tolerance") {
        if (!c.number(key, "kelvin >= 0", cfg.economy.skip_tolerance)) return false;
        if (!(cfg.economy.skip_tolerance >= 0))
            return c.fail("keyword 'skip_tolerance': '" + c.last() + "' must be >= 0 (kelvin)");
    } else if (key == "stop_above") {
        if (!c.number(key, "temperature T (K)", cfg.stop_above)) return false;
        if (!(is_temperature(cfg.stop_above) && cfg.stop_above > 0))
            return c.fail(not_temperature(key, c.last()));
    } else if (key == "contact_reuse") {
        if (!c.number(key, "fraction of a cell width in [0, 1], 0 = off", cfg.contact_reuse)) return false;
        if (!(cfg.contact_reuse >= 0 && cfg.contact_reuse <= 1))
            return c.fail("keyword 'contact_reuse': '" + c.last() + "' must be in [0, 1] (cell widths)");
    } else if (key == "lumped_biot") {
        if (!c.number(key, "Biot number >= 0, 0 = off", cfg.economy.lumped_biot)) return false;
        if (!(cfg.economy.lumped_biot >= 0))
            return c.fail("keyword 'lumped_biot': '" + c.last() + "' must be >= 0 (0 = off)");
    } else if (key == "backend_option") {
        std::string name, value;
        if (!c.word(key, "engine keyword", name) || !c.word(key, "value of '" + name + "'", value))
            return false;
        cfg.backend_options.emplace_back(name, value);
    }
    return true;
}

}  // namespace

std::string parse_fix_args(const std::vector<std::string>& args, int ntypes, FixConfig& cfg) {
    Cursor c(args);
    while (!c.done()) {
        const std::string key = c.next();
        if (!kKeywords.count(key)) return "unknown keyword '" + key + "'";
        if (!parse_keyword(c, key, ntypes, cfg)) return c.error;
    }
    if (cfg.grid == 0) return "keyword 'grid' is required (grid N)";
    if (cfg.shapes_from_atoms) {
        for (const char* key : {"shape", "shape_units", "orientation"})
            if (std::find(args.begin(), args.end(), key) != args.end())
                return std::string("keyword '") + key +
                       "' is not allowed with atom_style superquadric (each atom's shape, blockiness "
                       "and quaternion define its thermal body)";
    } else if (cfg.shapes.empty()) {
        return "keyword 'shape' is required (shape TYPE a b c m)";
    }
    if (std::find(args.begin(), args.end(), "initial_temperature") == args.end())
        return "keyword 'initial_temperature' is required (initial_temperature T0|v_name)";
    for (const auto& [id, t] : cfg.wall_temperatures)
        if (t != kAdiabaticWall && cfg.contact_model == "none")
            return "keyword 'wall_temperature' needs a contact_model other than none";
    if ((cfg.vtk_every > 0) != !cfg.vtk_prefix.empty())
        return "keywords 'vtk_every' and 'vtk_prefix' must be given together";
    if (cfg.scheme.empty()) cfg.scheme = cfg.backend == "cpu" ? "auto" : "euler";
    parse_scheme(cfg.scheme, cfg.scheme_id);  // a name of the table: checked where it was read
    if (cfg.estimate_every > 0 && !estimate_grid_problem(cfg.grid).empty())
        return "keyword 'error_estimate' " + estimate_grid_problem(cfg.grid) + " (got grid " +
               std::to_string(cfg.grid) + ")";
    if (cfg.area_correction && cfg.contact_model == "none")
        return "keyword 'area_correction yes' needs a contact_model other than none";
    // The engines run the explicit schemes (docs/opencl.md); implicit ones stay on the CPU.
    const Scheme s = cfg.scheme_id;
    if (cfg.backend != "cpu" && s != Scheme::Euler && s != Scheme::Rkl2 && s != Scheme::EulerFct && s != Scheme::Auto)
        return "keyword 'scheme': '" + cfg.scheme + "' is an implicit scheme and runs on the CPU only; backend " +
               cfg.backend + " runs euler, rkl2, euler-fct or auto (or use backend cpu)";
    if (!cfg.property_tables.empty())  // particles with tables run the explicit schemes
        if (const std::string bad = property_scheme_error(cfg.scheme_id); !bad.empty())
            return "keyword '" + std::string(cfg.property_tables.begin()->second->k.empty() ? "cp_table" : "k_table") +
                   "': " + bad;
    if (cfg.backend == "cpu" && !cfg.backend_options.empty())
        return "keyword '" + cfg.backend_options.front().first + "' needs backend opencl";
    return "";
}

bool atom_shape(const FixConfig& cfg, int type, double radius, Shape& out) {
    const auto it = cfg.shapes.find(type);
    if (it == cfg.shapes.end()) return false;
    out = cfg.shape_units == ShapeUnits::Radius ? it->second.scaled(radius) : it->second;
    return true;
}

}  // namespace ibd::lig
