// fix ibd/superquadric: the area correction (docs/contacts.md). The walls themselves are
// ThermalWalls (thermal_walls.hpp).
#include <cmath>

#include "atom.h"
#include "force.h"
#include "liggghts/fix_ibd_superquadric.h"
#include "fix_property_global.h"
#include "modify.h"
#include "pair_gran.h"

using namespace LAMMPS_NS;

// area_correction yes (fix heat/gran's): a softened Young's modulus Y overlaps more than the
// real one Y_orig under the same force; the area is taken at the real overlap
//   delta_orig = delta (Y*/Y*_orig)^(1/e),  1/Y* = (1 - nu_i^2)/Y_i + (1 - nu_j^2)/Y_j,
// e the normal model's stress-strain exponent (Hertz 3/2: delta ~ F^(2/3) Y*^(-2/3)).
void FixIbdSuperquadric::resolve_area_correction() {
    area_rule_ = {cfg_.contact_area, atom->ntypes, {}};
    if (!cfg_.area_correction) return;
    const int nt = atom->ntypes;
    auto table = [&](const char* name) {
        Fix* f = modify->find_fix_property(name, "property/global", "peratomtype", nt, 0, style, false);
        if (!f)
            fail(std::string("keyword 'area_correction yes' needs 'fix property/global ") + name +
                 " peratomtype' with " + std::to_string(nt) + " values");
        std::vector<double> v(nt);
        for (int t = 0; t < nt; ++t) v[t] = static_cast<FixPropertyGlobal*>(f)->compute_vector(t);
        return v;
    };
    const std::vector<double> y = table("youngsModulus"), nu = table("poissonsRatio"),
                              y0 = table("youngsModulusOriginal");
    auto* pair = static_cast<PairGran*>(force->pair_match("gran", 0));
    if (!pair) fail("keyword 'area_correction yes' needs a granular pair style (its stress-strain exponent)");
    const double expo = 1.0 / pair->stressStrainExponent();
    std::vector<double>& ratio = area_rule_.overlap_ratio;
    ratio.resize(static_cast<std::size_t>(nt) * nt);
    for (int i = 0; i < nt; ++i)
        for (int j = 0; j < nt; ++j) {
            if (!(y[i] > 0 && y[j] > 0 && y0[i] > 0 && y0[j] > 0))
                fail("keyword 'area_correction yes': youngsModulus and youngsModulusOriginal must be > 0");
            const double yeff = 1. / ((1. - std::pow(nu[i], 2.)) / y[i] + (1. - std::pow(nu[j], 2.)) / y[j]);
            const double yeff0 = 1. / ((1. - std::pow(nu[i], 2.)) / y0[i] + (1. - std::pow(nu[j], 2.)) / y0[j]);
            ratio[static_cast<std::size_t>(i) * nt + j] = std::pow(yeff / yeff0, expo);
        }
}
