// Arguments of `fix ID group ibd/superquadric ...`, parsed without LIGGGHTS so that the parser
// is unit-tested on its own. The fix turns a non-empty error string into error->all.
#pragma once
#include <array>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ibd/boundary.hpp"
#include "ibd/geometry.hpp"
#include "ibd/properties.hpp"
#include "ibd/solver.hpp"

namespace ibd::lig {

enum class ShapeUnits { Absolute, Radius };  // a, b, c in metres, or in units of atom radius
enum class DensitySource { Mass, Atom };     // rho = rmass / V_superquadric, or atom->density
// Contact area of two touching spheres (docs/contacts.md): Hertz a^2 = R* delta, or the area of
// the circle where the two spheres' surfaces intersect (fix heat/gran's default, "overlap").
enum class ContactArea { Hertz, Overlap };
// The value of `wall_temperature FIXID adiabatic`.
constexpr double kAdiabaticWall = -1;

struct FixConfig {
    int grid = 0;
    std::map<int, Shape> shapes;  // atom type -> shape (in ShapeUnits)
    // Set by the fix before parsing on atom_style superquadric (docs/sqhost.md): every atom
    // brings its own shape and orientation, and `shape`, `shape_units`, `orientation` are errors.
    bool shapes_from_atoms = false;
    double t0 = 0;
    std::string t0_variable;  // "name" of v_name, empty when t0 is a number
    int every = 1;
    // Empty until parsed: `auto` on backend cpu (the stable, cheapest scheme for the step),
    // `euler` on a pool engine (the only scheme it runs).
    std::string scheme;
    Scheme scheme_id = Scheme::Euler;  // `scheme` parsed (validate): what the library is given
    Precision precision = Precision::Double;
    ShapeUnits shape_units = ShapeUnits::Absolute;
    DensitySource density = DensitySource::Mass;
    bool orientation_random = false;
    long seed = 0;
    std::array<double, 4> q_fixed{1, 0, 0, 0};
    std::vector<std::pair<PatchSelector, PatchBc>> rules;  // later rules override earlier ones
    // Per rule: a LIGGGHTS region ID, or "" for a body-frame patch. A region rule holds on the
    // whole surface of the particles whose centre is inside the region (checked per thermal step).
    std::vector<std::string> rule_regions;
    int convection_rule = -1;          // index into rules of `convection property/atom`
    std::string h_property, tinf_property;  // fix property/atom variable names for per-atom convection
    double corner_width = 0.25;
    int vtk_every = 0;
    std::string vtk_prefix;
    std::string contact_model = "none";  // a name of ibd::contact_model_table(); none = no contact heat
    ContactArea contact_area = ContactArea::Hertz;
    // contact_reuse F: a contact's patch is kept while its point moves (body frame) and its radius
    // changes by less than F cell widths (ibd::ContactPatchCache; docs/contacts.md); 0 = rebuilt
    // every thermal step.
    double contact_reuse = 0.05;
    // wall_temperature FIXID T|adiabatic (repeatable): a fix wall/gran (primitive or mesh) held
    // at T (K) exchanges contact heat with the particles touching it; it overrides the wall's own
    // `temperature` (docs/contacts.md). kAdiabaticWall marks `adiabatic`.
    std::vector<std::pair<std::string, double>> wall_temperatures;
    // area_correction yes: contact areas from the overlap the unsoftened material would have,
    // delta (Y*/Y*_orig)^(1/stress-strain exponent), as fix heat/gran (docs/contacts.md).
    bool area_correction = false;
    // backend cpu (each particle's ParticleSolver, every scheme) or a pool engine of the core
    // backend table (opencl: forward Euler on an OpenCL device, docs/opencl.md), with its
    // options (device SPEC, swap_memory BYTES, backend_option KEY VALUE).
    std::string backend = "cpu";
    std::vector<std::pair<std::string, std::string>> backend_options;
    // skip yes|no, skip_tolerance DT, lumped_biot BI: what a particle may leave out
    // (ibd::StepEconomy; docs/performance.md).
    StepEconomy economy;
    // heat_generation TYPE constant QVOL | TYPE arrhenius Q A E: heat generated inside the
    // particles of a type (ibd::HeatGeneration; docs/sources.md). Types not listed generate none.
    std::map<int, HeatGeneration> generation;
    // heat_generation TYPE total v_name: W generated inside each particle of the type, an
    // atom-style variable evaluated every thermal step, spread over the volume as heatSource.
    std::map<int, std::string> generation_variables;
    // stop_above T: the run stops (ERROR, thermal runaway) when a particle's hottest cell exceeds
    // T kelvin after a thermal step; infinity (the default) never stops.
    double stop_above = std::numeric_limits<double>::infinity();
    // conductivity_tensor TYPE K11 K22 K33 K12 K13 K23: the particle interior's conductivity
    // tensor (W/(m K), body frame, symmetric positive definite; docs/sources.md). Contacts keep
    // the type's scalar thermalConductivity.
    std::map<int, Mat3> conductivity_tensors;
    // k_table TYPE N T1 k1 ... TN kN, cp_table TYPE N T1 c1 ...: temperature-dependent k(T),
    // c_p(T) of the particles' interior (ibd::PropertyTables, docs/sources.md); one object per
    // type, shared by its particles. Contacts keep the type's scalar thermalConductivity.
    std::map<int, std::shared_ptr<PropertyTables>> property_tables;
    // error_estimate every N [sample S]: every N thermal steps, the time and grid error of that
    // step for S resolved particles (ibd/error_estimate.hpp, docs/accuracy.md); 0 = off.
    int estimate_every = 0;
    int estimate_sample = 8;
};

// args: the words after the style name. Returns "" on success, else a message that names the
// offending keyword and value.
std::string parse_fix_args(const std::vector<std::string>& args, int ntypes, FixConfig& out);

// Shape of an atom of `type` and `radius` in metres; false when the type has no shape.
bool atom_shape(const FixConfig& cfg, int type, double radius, Shape& out);

}  // namespace ibd::lig
