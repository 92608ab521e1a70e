// Contact heat transfer between two bodies, each with its own grid (docs/method.md section 3).
//
// A contact is applied to each body as heat sources spread over a small patch of boundary
// cells; the heat rate into body 1 is exactly the rate out of body 2 (pairwise conservation).
// Models sit behind one table (contact_model keyword): none, liggghts, slab_pointsource.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "ibd/metric.hpp"
#include "ibd/solver.hpp"

namespace ibd {

// How a model wants its patch built (ContactModel::patch_rule).
struct PatchRule {
    // The patch disc has radius max(a, spread * h), h = sqrt(area) of the boundary face the
    // contact point falls on: heat is spread over a disc the grid resolves and the model
    // supplies the constriction from a to that radius (docs/contacts.md, grid-converged heat).
    double spread = 0;
    // Patch temperature weighted by the flux density of an isothermal disc, 1/sqrt(b^2 - r^2),
    // and extrapolated to the surface (ContactPatch), instead of the area-weighted cells behind
    // the faces: with uniform flux in, that weighting reads the temperature an isothermal contact
    // would have (reciprocity), so the grid converges to it.
    bool isothermal_probe = false;
};

// The grid cells of one body that receive a contact's heat: the boundary faces that overlap the
// disc of radius b (PatchRule) around the contact point, in the plane tangent to the surface
// there. Heat enters uniformly over the disc (`weights`: overlap area of each face over the
// disc's, into the cell behind the face). With PatchRule::isothermal_probe the patch temperature
// is the surface temperature extrapolated from the two cell layers under the faces
// (`probe_cells`, `probe`; the part that depends on the face flux, the lag, is the model's);
// otherwise the area-weighted cells behind the faces.
struct ContactPatch {
    std::vector<std::size_t> cells;        // behind each face of the patch
    std::vector<double> weights;           // flux share per face, sum 1
    std::vector<std::size_t> probe_cells;  // the cells the patch temperature reads
    std::vector<double> probe;             // their weights, sum 1
    double area = 0;                       // m^2, the disc's area on the surface (sum of overlaps)
    double equivalent_radius = 0;          // b, the disc's radius, m
    // The lag between the surface and the extrapolated cell temperatures: sum_f t_f w_f / A_f
    // (1/m^2; t_f the face's temperature weight, w_f its flux share, A_f its area) and the depth
    // of the first cell layer (twice the centre-to-face distance of the finite-volume Dirichlet
    // face, m), averaged with those same weights.
    double inverse_area = 0;
    double cell_depth = 0;
    // A lumped particle (ParticleSolver::lumps) takes contact heat as a whole: one source (cell
    // 0; a lumped step sums its sources), its energy-equivalent temperature on the contact, its
    // whole heat capacity in the exchange bound, and no grid behind the contact (inverse_area 0:
    // the model supplies the whole constriction). No point is located and no face gathered.
    bool whole_body = false;
};
ContactPatch make_contact_patch(const ParticleSolver& body, const Vec3& body_point, double radius,
                                const PatchRule& rule = {});
// The whole-body patch of a lumped particle for a contact of radius `radius`, m.
ContactPatch make_lumped_contact_patch(double radius);

// A contact's patch kept from one thermal step to the next while the contact point (body frame,
// so a rotation of the particle moves it too) has moved less than `tolerance` cell widths and the
// disc radius has changed by less than that, and rebuilt otherwise or on another body; a cell
// width is L h (scale times the grid spacing in xi). Locating the point (the Newton inverse map)
// and gathering the faces are the expensive part of a contact (docs/contacts.md, "Patch reuse").
// tolerance 0: rebuilt at every call, make_contact_patch's result bit for bit. A lumped body gets
// its whole-body patch instead (make_lumped_contact_patch), rebuilt when it stops being lumped.
class ContactPatchCache {
public:
    const ContactPatch& patch(const ParticleSolver& body, const Vec3& body_point, double radius,
                              const PatchRule& rule, double tolerance);
    // patch_heat_capacity of the kept patch (computed once per rebuild).
    double heat_capacity() const { return capacity_; }
    bool rebuilt() const { return rebuilt_; }  // the last patch() call built a new patch
    void clear() { valid_ = false; }

private:
    ContactPatch patch_;
    Vec3 point_{};
    double radius_ = 0, scale_ = 0, capacity_ = 0;
    const Metric* metric_ = nullptr;
    bool valid_ = false, rebuilt_ = false;
};

// The patch temperature (ContactPatch::probe), and its heat capacity rho c_p V (J/K); for a
// whole-body patch the energy-equivalent temperature and the particle's heat capacity.
double patch_temperature(const ParticleSolver& body, const ContactPatch& p);
double patch_heat_capacity(const ParticleSolver& body, const ContactPatch& p);

// How far the patch temperature swings per unit swing of its cells: the sum of |probe weights|
// (1 for an area-weighted probe or a whole body, > 1 where the isothermal probe extrapolates to
// the surface). Under a scheme whose stiff modes flip sign (SchemeEntry::rings) the fix divides
// the side's heat capacity by it for the exchange bound (docs/contacts.md, "Explicit coupling
// and the scheme").
double probe_gain(const ContactPatch& p);

// Adds the patch's share of `watts` to `sources`.
void add_patch_sources(const ContactPatch& p, double watts, std::vector<PointSource>& sources);

struct ContactSide {
    double k = 1;                // W/(m K)
    double alpha = 1;            // m^2/s
    double t_near = 0;           // patch temperature, K
    double patch_radius = 0;     // equivalent radius of the patch, m
    double heat_capacity = 0;    // of the patch cells, J/K (bounds the explicit exchange)
    // ContactPatch::inverse_area and cell_depth; inverse_area 0: no grid behind this side (a
    // wall at a prescribed temperature), the model supplies the whole constriction.
    double inverse_area = 0;     // 1/m^2
    double cell_depth = 0;       // m
};

struct ContactGeometry {
    double area = 0;  // contact area A, m^2 (contact radius a = sqrt(A / pi))
    double age = 0;   // time since the contact began, s (at the middle of the step)
    double dt = 0;    // the thermal step the rate is applied over, s
};

struct ContactHeat {
    double q1 = 0;         // heat rate into body 1, W (body 2 receives -q1)
    double t_contact = 0;  // contact-face temperature, K
    double r1 = 0, r2 = 0; // resistances contact-to-patch, K/W
    // > 1 where the exchange bound (exchange() in contact.cpp) stretched the model's resistance:
    // the rate is then the thermal step's, not the model's.
    double stretch = 1;
};

class ContactModel {
public:
    virtual ~ContactModel() = default;
    virtual ContactHeat evaluate(const ContactGeometry& g, const ContactSide& s1,
                                 const ContactSide& s2) const = 0;
    // How make_contact_patch should build this model's patches.
    virtual PatchRule patch_rule() const { return {}; }
};

struct ContactModelEntry {
    const char* name;
    const char* summary;
    std::unique_ptr<ContactModel> (*create)();
};
const std::vector<ContactModelEntry>& contact_model_table();
std::unique_ptr<ContactModel> make_contact_model(const std::string& name);  // null if unknown
std::string contact_model_names();

// A contact's area history in a few annuli, each with the time it came into contact, so that a
// growing contact (an impact) is not treated as if all of it had touched from the start. The
// effective age t_eff satisfies A / sqrt(t_eff) = sum_i dA_i / sqrt(t - t_i): the weighting of
// the semi-infinite surface flux k / sqrt(pi alpha t) (docs/method.md section 3.6). Shrinking removes the
// youngest annuli first (the outer rim leaves first on Hertzian unloading). Memory is bounded:
// beyond kSlots annuli the two neighbours closest in log-age are merged, keeping their area and
// their flux weight at the time of the merge (error against the full history: test_contact).
class ContactHistory {
public:
    static constexpr int kSlots = 16;
    // Sets the contact's area from time `start` on (start >= every earlier call's start).
    void update(double start, double area);
    double area() const;
    double effective_age(double now) const;
    // Fixed-size state for migration and restart: 2 * kSlots + 1 doubles.
    static constexpr int kPackedSize = 2 * kSlots + 1;
    void pack(double* out) const;
    void unpack(const double* in);

private:
    double da_[kSlots] = {};
    double t0_[kSlots] = {};
    int used_ = 0;
};

namespace contact {
// Finite-slab shape function S(xi, tau) = xi + (2/pi) sum_n (1/n) sin(n pi xi) exp(-(n pi)^2 tau)
// of docs/method.md section 3.3 (slab profile (T_c - T)/(T_c - T_s) at x = xi dS, time tau = alpha t / dS^2).
double slab_shape(double xi, double tau);
// Conductance per area of the slab near the contact, W/(m^2 K): k S / dx with the gradient
// sample distance dx = 0.5 sqrt(alpha t) (dx / (2 sqrt(alpha t)) = 0.25), capped at the slab width.
double slab_conductance(double k, double alpha, double age, double slab_width);

// Isothermal disc of radius a on a half-space at rest, raised suddenly t ago: resistance from
// the disc to the far field, 1 / (4 k a f(alpha t / a^2)) with f the correlation of
// docs/contacts.md (exact at both ends: pi/4 (1 + 1/sqrt(pi tau)) and 1 + 2/(pi^1.5 sqrt tau)).
double disc_conductance_factor(double tau);
double disc_resistance(double k, double alpha, double a, double t);
// Uniform flux over a disc of radius b on a half-space, switched on t ago, its surface
// temperature read with the isothermal-disc weight 1/(2 pi b sqrt(b^2 - r^2)): resistance
// K(alpha t / b^2) / (pi k b), K(tau) = int_0^inf J1(x) sin(x) erf(x sqrt(tau)) / x^2 dx
// (-> pi/4: the isothermal disc's 1/(4 k b), by reciprocity; -> 2 sqrt(tau/pi): one-dimensional).
double probe_integral(double tau);
double resolved_resistance(double k, double alpha, double b, double t);
// The lag of the patch temperature behind the surface, per unit flux, times k (m): a half-space
// under a constant surface flux switched on t ago, surface temperature minus the extrapolation
// T1 + (T1 - T2)/8 from the means T1, T2 over the first two layers of depth H (the quadratic
// through the surface flux and the cell centres H/2, 3H/2). 3H/8 late (a linear profile gives
// T1 + (T1 - T2)/8 = T_s - (3/4) q H / (2k)); 2 sqrt(alpha t/pi) - (9/8) alpha t / H early.
double probe_lag(double alpha, double t, double depth);
}  // namespace contact

}  // namespace ibd
