// The thermal bodies of fix ibd/superquadric's particles as the host defines them, behind one
// interface chosen once when the fix is made (docs/liggghts.md, "Layout of the adapter"):
//  SphereBodies (any host): the body of each atom type comes from the `shape` keyword, scaled
//    to the atom's radius; the orientation starts fixed or random (`orientation`) and is
//    integrated from the atom's omega; contacts are those of the atoms' spheres.
//  SqBodies (atom_style superquadric, docs/sqhost.md): each atom's own superquadric and
//    quaternion (fix nve/superquadric integrates it); contacts as the host's superquadric surface
//    model finds them (sq_atoms.hpp).
// Every contact function takes the bounding spheres' overlap as found: it decides whether the
// bodies touch, and gives the contact point (offset from the centre of i, world frame) and the
// contact area. Pair geometry is computed in the order of tags, so that both owners get the
// same bits.
#pragma once
#include <algorithm>
#include <array>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "ibd/geometry.hpp"
#include "liggghts/contact_exchange.hpp"
#include "liggghts/contact_pairs.hpp"
#include "liggghts/fix_args.hpp"
#include "liggghts/sq_atoms.hpp"

namespace LAMMPS_NS {
class Atom;
class Error;
class PrimitiveWall;
class TriMesh;
}  // namespace LAMMPS_NS

namespace ibd::lig {

class ThermalBodies {
public:
    virtual ~ThermalBodies() = default;
    // Thermal body of local atom i; false when it has none.
    virtual bool shape(int i, Shape& out) const = 0;
    // Why atom i (new, in the group) cannot get a body, or "" (a type without a shape is
    // reported separately: unshaped_type).
    virtual std::string shape_problem(int i) const = 0;
    // `type` when atoms of that type have no body by definition (no `shape` for it), else 0.
    virtual int unshaped_type(int type) const = 0;
    // Distinct shapes `count` new particles may bring (the memory check's metric tables).
    virtual double new_shapes(int count) const = 0;
    virtual Quaternion initial_orientation(int i) const = 0;
    // The orientation of atom i after a DEM step of dt; `lumps`: its field is uniform (nothing
    // reads the orientation of a lumped particle, so the sphere host leaves it).
    virtual void orient(int i, bool lumps, double dt, Quaternion& q) const = 0;
    // Whether contact geometry may run on several threads (the host's superquadric functions may not).
    virtual bool threaded_contacts() const = 0;

    // This step's pairs start: what the last step kept is dropped.
    virtual void begin_pairs() = 0;
    // Bounding spheres of i and j (local or ghost) overlap: do the bodies? Keeps what
    // pair_geometry needs.
    virtual bool pair_touches(int i, int j) = 0;
    // Area of the touching pair i (owned) and j (partner `tag`); offset of the contact point.
    virtual double pair_geometry(int i, long tag, int j, const AreaRule& rule, Offset& offset) const = 0;
    // The bounding sphere of i overlaps a primitive wall: does the body?
    virtual bool wall_touches(int i, LAMMPS_NS::PrimitiveWall* wall) const = 0;
    virtual double wall_geometry(int i, LAMMPS_NS::PrimitiveWall* wall, int wall_type, const AreaRule& rule,
                                 Offset& offset) const = 0;
    // The bounding sphere of i overlaps triangle hit.tri of `mesh`: does the body?
    virtual bool triangle_touches(int i, LAMMPS_NS::TriMesh* mesh, const MeshHit& hit) const = 0;
    virtual double triangle_geometry(int i, LAMMPS_NS::TriMesh* mesh, const MeshHit& hit, int wall_type,
                                     const AreaRule& rule, Offset& offset) const = 0;
};

class SphereBodies final : public ThermalBodies {
public:
    SphereBodies(LAMMPS_NS::Atom* atom, const FixConfig& cfg) : atom_(atom), cfg_(cfg) {}
    bool shape(int i, Shape& out) const override;
    std::string shape_problem(int) const override { return ""; }
    int unshaped_type(int type) const override { return cfg_.shapes.count(type) ? 0 : type; }
    double new_shapes(int) const override { return static_cast<double>(cfg_.shapes.size()); }
    Quaternion initial_orientation(int i) const override;
    void orient(int i, bool lumps, double dt, Quaternion& q) const override;
    bool threaded_contacts() const override { return true; }
    void begin_pairs() override {}
    bool pair_touches(int, int) override { return true; }
    double pair_geometry(int i, long tag, int j, const AreaRule& rule, Offset& offset) const override;
    bool wall_touches(int, LAMMPS_NS::PrimitiveWall*) const override { return true; }
    double wall_geometry(int i, LAMMPS_NS::PrimitiveWall* wall, int wall_type, const AreaRule& rule,
                         Offset& offset) const override;
    bool triangle_touches(int, LAMMPS_NS::TriMesh*, const MeshHit&) const override { return true; }
    double triangle_geometry(int i, LAMMPS_NS::TriMesh* mesh, const MeshHit& hit, int wall_type, const AreaRule& rule,
                             Offset& offset) const override;

private:
    LAMMPS_NS::Atom* atom_;
    const FixConfig& cfg_;
};

class SqBodies final : public ThermalBodies {
public:
    SqBodies(LAMMPS_NS::Atom* atom, LAMMPS_NS::Error* error) : atom_(atom), error_(error) {}
    bool shape(int i, Shape& out) const override;
    std::string shape_problem(int i) const override;
    int unshaped_type(int) const override { return 0; }
    double new_shapes(int count) const override { return std::min<double>(count, 16); }
    Quaternion initial_orientation(int i) const override;
    void orient(int i, bool lumps, double dt, Quaternion& q) const override;
    bool threaded_contacts() const override { return false; }
    void begin_pairs() override { pairs_.clear(); }
    bool pair_touches(int i, int j) override;
    double pair_geometry(int i, long tag, int j, const AreaRule& rule, Offset& offset) const override;
    bool wall_touches(int i, LAMMPS_NS::PrimitiveWall* wall) const override;
    double wall_geometry(int i, LAMMPS_NS::PrimitiveWall* wall, int wall_type, const AreaRule& rule,
                         Offset& offset) const override;
    bool triangle_touches(int i, LAMMPS_NS::TriMesh* mesh, const MeshHit& hit) const override;
    double triangle_geometry(int i, LAMMPS_NS::TriMesh* mesh, const MeshHit& hit, int wall_type, const AreaRule& rule,
                             Offset& offset) const override;

private:
    LAMMPS_NS::Atom* atom_;
    LAMMPS_NS::Error* error_;
    // This step's pair contacts by (index of the lower tag, index of the other), local or ghost.
    std::map<std::pair<int, int>, sq::Contact> pairs_;
};

// SqBodies when the host gives each atom its superquadric (sq::host_has_shapes), else SphereBodies.
std::unique_ptr<ThermalBodies> make_thermal_bodies(LAMMPS_NS::Atom* atom, LAMMPS_NS::Error* error,
                                                   const FixConfig& cfg);

}  // namespace ibd::lig
