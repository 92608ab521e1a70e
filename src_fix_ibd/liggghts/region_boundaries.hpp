// Boundary rules of fix ibd/superquadric bound to regions (surface_temperature / surface_flux
// with a region ID; docs/liggghts.md): the rules that hold for a particle are the patch rules
// and the region rules whose region contains its centre; each combination (a mask of region
// rules) has one Boundary, built once and shared by the particles (one PatchMap each).
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "ibd/boundary.hpp"
#include "liggghts/fix_args.hpp"

namespace LAMMPS_NS {
class Domain;
}

namespace ibd::lig {

class RegionBoundaries {
public:
    struct Choice {
        Boundary boundary;
        int convection_slot = -1;  // index into Boundary::values of `convection property/atom`
    };
    // The rules' region IDs as the domain's region indices: "" or why not (at construction and
    // in every init, regions may have been re-made).
    std::string resolve(const FixConfig& cfg, LAMMPS_NS::Domain* domain);
    bool any_region() const;
    // Before a pass over the particles (LIGGGHTS' Region::prematch).
    void prematch() const;
    // Bit r set when rule r is bound to a region that contains x.
    std::uint64_t mask(const double* x) const;
    const Choice& choice(std::uint64_t mask);

private:
    const FixConfig* cfg_ = nullptr;
    LAMMPS_NS::Domain* domain_ = nullptr;
    std::vector<int> rule_region_;             // per rule: domain region index or -1
    std::map<std::uint64_t, Choice> choices_;  // by mask of active region rules
};

}  // namespace ibd::lig
