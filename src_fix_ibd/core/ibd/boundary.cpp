#include "ibd/boundary.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "ibd/kernel.hpp"

namespace ibd {

namespace {
const std::pair<const char*, PatchSelector> kPatchNames[] = {
    {"all", PatchSelector::All},        {"+x", PatchSelector::PlusX},
    {"-x", PatchSelector::MinusX},      {"+y", PatchSelector::PlusY},
    {"-y", PatchSelector::MinusY},      {"+z", PatchSelector::PlusZ},
    {"-z", PatchSelector::MinusZ},      {"corners", PatchSelector::Corners},
    {"rest", PatchSelector::Rest},
};

bool parse_number(const std::string& s, double& out) {
    if (s.empty()) return false;
    char* end = nullptr;
    out = std::strtod(s.c_str(), &end);
    return end && *end == '\0' && std::isfinite(out);
}

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> parts;
    std::string cur;
    std::istringstream in(s);
    while (std::getline(in, cur, sep)) parts.push_back(cur);
    if (!s.empty() && s.back() == sep) parts.emplace_back();
    return parts;
}

// Does rule `p` select boundary face (d, side) with tangential cell coordinates pe, pf?
bool selects(PatchSelector p, int n, int d, int side, int pe, int pf, double corner_width) {
    switch (p) {
    case PatchSelector::All: return true;
    case PatchSelector::PlusX: return d == 0 && side == 1;
    case PatchSelector::MinusX: return d == 0 && side == 0;
    case PatchSelector::PlusY: return d == 1 && side == 1;
    case PatchSelector::MinusY: return d == 1 && side == 0;
    case PatchSelector::PlusZ: return d == 2 && side == 1;
    case PatchSelector::MinusZ: return d == 2 && side == 0;
    case PatchSelector::Corners: {
        const double h = 2.0 / n;
        const double xe = std::fabs(-1.0 + (pe + 0.5) * h), xf = std::fabs(-1.0 + (pf + 0.5) * h);
        return xe >= 1.0 - corner_width && xf >= 1.0 - corner_width;
    }
    case PatchSelector::Rest: return true;
    }
    return false;
}
}  // namespace

bool parse_patch(const std::string& word, PatchSelector& out) {
    for (const auto& [name, sel] : kPatchNames)
        if (word == name) {
            out = sel;
            return true;
        }
    return false;
}

std::string patch_name(PatchSelector p) {
    for (const auto& [name, sel] : kPatchNames)
        if (sel == p) return name;
    return "?";
}

PatchBc PatchBc::dirichlet(double t) { return {IBD_BC_DIRICHLET, t, 0, 0}; }
PatchBc PatchBc::neumann(double flux_in) { return {IBD_BC_NEUMANN, flux_in, 0, 0}; }
PatchBc PatchBc::robin(double h, double t_inf) { return {IBD_BC_ROBIN, 0, h, t_inf}; }

bool parse_bc(const std::string& text, PatchSelector& patch, PatchBc& bc, std::string& error) {
    const auto parts = split(text, ':');
    if (parts.size() < 2) {
        error = "'" + text + "' is not PATCH:TYPE:VALUE";
        return false;
    }
    if (!parse_patch(parts[0], patch)) {
        error = "unknown patch '" + parts[0] + "' (all +x -x +y -y +z -z corners rest)";
        return false;
    }
    const std::string& type = parts[1];
    const std::size_t want = type == "robin" ? 4 : 3;
    if (type != "dirichlet" && type != "neumann" && type != "robin") {
        error = "unknown condition '" + type + "' (dirichlet neumann robin)";
        return false;
    }
    if (parts.size() != want) {
        error = "'" + text + "': " + type + " takes " + std::to_string(want - 2) + " value(s)";
        return false;
    }
    double v1 = 0, v2 = 0;
    if (!parse_number(parts[2], v1) || (want == 4 && !parse_number(parts[3], v2))) {
        error = "'" + text + "': value is not a finite number";
        return false;
    }
    if (type == "dirichlet") bc = PatchBc::dirichlet(v1);
    else if (type == "neumann") bc = PatchBc::neumann(v1);
    else {
        if (v1 < 0) {
            error = "'" + text + "': robin coefficient h must be >= 0";
            return false;
        }
        bc = PatchBc::robin(v1, v2);
    }
    return true;
}

PatchMap::PatchMap(int n, const std::vector<PatchSelector>& rules, double corner_width)
    : n_(n), rules_(rules), corner_width_(corner_width),
      ids_(6 * static_cast<std::size_t>(n) * n, 0) {
    if (rules.size() > 250) throw std::invalid_argument("at most 250 boundary rules");
    for (std::size_t r = 0; r < rules.size(); ++r)
        for (int d = 0; d < 3; ++d)
            for (int side = 0; side < 2; ++side)
                for (int pe = 0; pe < n; ++pe)
                    for (int pf = 0; pf < n; ++pf) {
                        unsigned char& id = ids_[bface_index(n, d, side, pe, pf)];
                        if (rules[r] == PatchSelector::Rest && id != 0) continue;
                        if (selects(rules[r], n, d, side, pe, pf, corner_width))
                            id = static_cast<unsigned char>(r + 1);
                    }
    std::vector<bool> seen(rules.size() + 1, false);
    for (unsigned char id : ids_) seen[id] = true;
    for (std::size_t id = 0; id < seen.size(); ++id)
        if (seen[id]) used_.push_back(static_cast<unsigned char>(id));
}

Boundary Boundary::adiabatic(int n) {
    return {std::make_shared<const PatchMap>(n, std::vector<PatchSelector>{}), {PatchBc{}}};
}

Boundary Boundary::from_rules(int n, const std::vector<std::pair<PatchSelector, PatchBc>>& rules,
                              double corner_width) {
    std::vector<PatchSelector> sel;
    Boundary b;
    b.values.push_back(PatchBc{});
    for (const auto& [p, bc] : rules) {
        sel.push_back(p);
        b.values.push_back(bc);
    }
    b.map = std::make_shared<const PatchMap>(n, sel, corner_width);
    return b;
}

template <class Real> std::vector<Real> Boundary::packed() const {
    std::vector<Real> out;
    out.reserve(values.size() * IBD_PATCH_STRIDE);
    for (const PatchBc& v : values) {
        out.push_back(static_cast<Real>(v.type));
        out.push_back(static_cast<Real>(v.value));
        out.push_back(static_cast<Real>(v.h));
        out.push_back(static_cast<Real>(v.t_inf));
    }
    return out;
}
template std::vector<double> Boundary::packed<double>() const;
template std::vector<float> Boundary::packed<float>() const;

std::vector<double> Boundary::packed_for_bound(double h_scale) const {
    std::vector<double> out = packed<double>();
    for (std::size_t p = 0; p < values.size(); ++p)
        if (values[p].type == IBD_BC_ROBIN && values[p].h > 0)
            out[p * IBD_PATCH_STRIDE + 2] = std::exp2(std::ceil(std::log2(values[p].h * h_scale)));
    return out;
}

bool Boundary::holds_within(double lo, double hi, double tol) const {
    const auto near = [&](double t) { return std::fabs(t - lo) <= tol && std::fabs(t - hi) <= tol; };
    for (unsigned char id : map->used_ids()) {
        const PatchBc& v = values[id];
        const bool still = (v.type == IBD_BC_NEUMANN && v.value == 0) ||
                           (v.type == IBD_BC_DIRICHLET && near(v.value)) ||
                           (v.type == IBD_BC_ROBIN && (v.h == 0 || near(v.t_inf)));
        if (!still) return false;
    }
    return true;
}

bool Boundary::has_type(int type) const {
    for (std::size_t p = 0; p < values.size(); ++p) {
        if (values[p].type != type) continue;
        for (unsigned char id : map->ids())
            if (id == p) return true;
    }
    return false;
}

}  // namespace ibd
