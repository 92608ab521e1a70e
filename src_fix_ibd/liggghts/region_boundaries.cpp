// RegionBoundaries (region_boundaries.hpp).
#include "liggghts/region_boundaries.hpp"

#include <algorithm>

#include "domain.h"
#include "region.h"

namespace ibd::lig {

std::string RegionBoundaries::resolve(const FixConfig& cfg, LAMMPS_NS::Domain* domain) {
    cfg_ = &cfg;
    domain_ = domain;
    rule_region_.assign(cfg.rules.size(), -1);
    for (std::size_t r = 0; r < cfg.rules.size(); ++r) {
        if (cfg.rule_regions[r].empty()) continue;
        const char* key = cfg.rules[r].second.type == IBD_BC_NEUMANN ? "surface_flux" : "surface_temperature";
        rule_region_[r] = domain->find_region(cfg.rule_regions[r].c_str());
        if (rule_region_[r] < 0)
            return std::string("keyword '") + key + "': '" + cfg.rule_regions[r] +
                   "' is neither a patch (all|+x|-x|+y|-y|+z|-z|corners|rest) nor a region ID";
        if (r >= 64) return std::string("keyword '") + key + "': at most 64 boundary rules with regions";
    }
    return "";
}

bool RegionBoundaries::any_region() const {
    return std::any_of(rule_region_.begin(), rule_region_.end(), [](int r) { return r >= 0; });
}

void RegionBoundaries::prematch() const {
    for (int r : rule_region_)
        if (r >= 0) domain_->regions[r]->prematch();
}

std::uint64_t RegionBoundaries::mask(const double* x) const {
    std::uint64_t m = 0;
    for (std::size_t r = 0; r < rule_region_.size(); ++r)
        if (rule_region_[r] >= 0 && domain_->regions[rule_region_[r]]->match(x[0], x[1], x[2]))
            m |= std::uint64_t(1) << r;
    return m;
}

const RegionBoundaries::Choice& RegionBoundaries::choice(std::uint64_t mask) {
    auto it = choices_.find(mask);
    if (it != choices_.end()) return it->second;
    Choice c;
    std::vector<std::pair<PatchSelector, PatchBc>> active;
    for (std::size_t r = 0; r < cfg_->rules.size(); ++r) {
        if (rule_region_[r] >= 0 && !(mask >> r & 1)) continue;
        if (static_cast<int>(r) == cfg_->convection_rule) c.convection_slot = static_cast<int>(active.size()) + 1;
        active.push_back(cfg_->rules[r]);
    }
    c.boundary = Boundary::from_rules(cfg_->grid, active, cfg_->corner_width);
    return choices_.emplace(mask, std::move(c)).first->second;
}

}  // namespace ibd::lig
