// Boundary patches of the computational cube and the condition held on each.
#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ibd/kernel.hpp"  // IBD_BC_* patch types
#include "ibd/object_id.hpp"

namespace ibd {

// Where a rule applies: the whole surface, one face of the cube, the eight corner regions
// (boundary faces whose two tangential |xi| are both >= 1 - corner_width), or every face no
// earlier rule assigned.
enum class PatchSelector { All, PlusX, MinusX, PlusY, MinusY, PlusZ, MinusZ, Corners, Rest };

bool parse_patch(const std::string& word, PatchSelector& out);
std::string patch_name(PatchSelector p);

// Condition on a patch; type is one of IBD_BC_NEUMANN / IBD_BC_DIRICHLET / IBD_BC_ROBIN.
struct PatchBc {
    int type = 0;
    double value = 0;  // Dirichlet: temperature K; Neumann: flux into the body W/m^2
    double h = 0;      // Robin: W/(m^2 K)
    double t_inf = 0;  // Robin: fluid temperature K
    static PatchBc dirichlet(double t);
    static PatchBc neumann(double flux_in);
    static PatchBc robin(double h, double t_inf);
    bool operator==(const PatchBc& o) const {
        return type == o.type && value == o.value && h == o.h && t_inf == o.t_inf;
    }
};

// Parses "PATCH:dirichlet:T", "PATCH:neumann:FLUX" or "PATCH:robin:H:TINF". On failure returns
// false and sets `error` to a message naming the bad part.
bool parse_bc(const std::string& text, PatchSelector& patch, PatchBc& bc, std::string& error);

// Which rule owns each boundary face: id 0 = no rule (adiabatic), id r+1 = rule r. Shared by
// every particle with the same grid and rule list. Layout of kernels/ibd_kernel.h (bpatch).
class PatchMap {
public:
    PatchMap(int n, const std::vector<PatchSelector>& rules, double corner_width = 0.25);
    int n() const { return n_; }
    std::size_t rule_count() const { return rules_.size(); }
    const std::vector<PatchSelector>& rules() const { return rules_; }
    const std::vector<unsigned char>& ids() const { return ids_; }
    // Patch ids that own at least one face (ascending).
    const std::vector<unsigned char>& used_ids() const { return used_; }
    double corner_width() const { return corner_width_; }
    // Serial number of this map (object_id.hpp): what caches of derived tables key on.
    std::uint64_t id() const { return id_; }

private:
    int n_;
    std::vector<PatchSelector> rules_;
    double corner_width_;
    std::vector<unsigned char> ids_;
    std::vector<unsigned char> used_;
    std::uint64_t id_ = next_object_id();
};

// A particle's boundary: the shared map plus one condition per rule (index 0: adiabatic).
struct Boundary {
    std::shared_ptr<const PatchMap> map;
    std::vector<PatchBc> values;

    // All faces adiabatic.
    static Boundary adiabatic(int n);
    static Boundary from_rules(int n, const std::vector<std::pair<PatchSelector, PatchBc>>& rules,
                               double corner_width = 0.25);
    // The kernel's patch table, 4 numbers per patch.
    template <class Real> std::vector<Real> packed() const;
    // The table used for the stability bound of a unit-size, unit-conductivity particle: every
    // Robin coefficient made dimensionless (h L / k, `h_scale` = L / k) and rounded up to the
    // next power of two (a stiffer face bounds the real one, and the bound's cache stays small).
    std::vector<double> packed_for_bound(double h_scale) const;
    bool has_type(int type) const;
    // True when no face moves heat into a field whose values all lie in [lo, hi] by more than
    // `tol` kelvin of driving difference: zero Neumann flux, and every Dirichlet value / Robin
    // fluid temperature within `tol` of both lo and hi. With lo == hi == t and tol == 0: a field
    // uniformly at t exchanges no heat through any face.
    bool holds_within(double lo, double hi, double tol) const;
};

}  // namespace ibd
