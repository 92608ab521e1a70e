// The walls of fix ibd/superquadric (docs/contacts.md, "Walls"): every fix wall/gran defined
// before the fix is a wall of the ledger (f_ID[14 + w]), in deck order, primitive or mesh, each
// surface (the primitive, or each mesh) with its temperature and conductivity; which owned
// particles overlap which triangles this thermal step (as fix wall/gran finds them), and each wall
// contact's geometry (asked of the host's thermal bodies) and wall side. Contacts name their wall
// surface as a Partner of kind Wall (contact_exchange.hpp).
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "liggghts/contact_exchange.hpp"
#include "liggghts/fix_args.hpp"
#include "liggghts/thermal_bodies.hpp"

namespace LAMMPS_NS {
class Atom;
class FixMeshSurface;
class FixWallGran;
class Modify;
class PrimitiveWall;
}  // namespace LAMMPS_NS

namespace ibd::lig {

class ThermalWalls {
public:
    // One mesh of a mesh wall, or the primitive of a primitive wall (mesh null).
    struct Surface {
        LAMMPS_NS::FixMeshSurface* mesh = nullptr;
        double temperature = 0;  // K (from the mesh's Temp, the wall's own, or wall_temperature)
        double k = 0;            // thermalConductivity of the surface's atom type
        bool thermal = false;    // exchanges heat (else adiabatic)
    };
    struct Wall {
        std::string id;
        LAMMPS_NS::FixWallGran* fix = nullptr;
        LAMMPS_NS::PrimitiveWall* primitive = nullptr;  // null for a mesh wall
        std::vector<Surface> surfaces;                  // one per mesh (one for a primitive)
        bool thermal() const;
    };
    // When the fix is made: the walls of the deck so far (they fix the global vector's length).
    // "" or why not.
    std::string count(LAMMPS_NS::Modify* modify);
    // In every init (walls may have been re-made): surfaces, temperatures, conductivities
    // (per atom type, index type - 1). "" or why not.
    std::string resolve(LAMMPS_NS::Modify* modify, LAMMPS_NS::Atom* atom, const FixConfig& cfg,
                        const std::vector<double>& conductivity, bool contact_model);
    int size() const { return static_cast<int>(walls_.size()); }

    // Before the contacts of a thermal step: the triangles each owned atom with a body overlaps.
    void find_mesh_hits(LAMMPS_NS::Atom* atom, const std::function<bool(int)>& has_body, const ThermalBodies& bodies);
    // Thermal wall surfaces that owned atom i's body overlaps: primitive walls with no index
    // (-1), triangles with their index in this step's hits of i.
    void touching(int i, LAMMPS_NS::Atom* atom, const ThermalBodies& bodies, ContactExchange::Touching& out) const;
    // Contact point (offset from the centre of i) and area against `wall` (`hit` as touching gave).
    double geometry(int i, Partner wall, int hit, const ThermalBodies& bodies, const AreaRule& rule,
                    Offset& offset) const;
    ContactSide side(Partner wall, const ContactSlot& own) const;
    // A new triangle contact continues the contact of a coplanar neighbour triangle of the same
    // mesh that the particle just left (it rolled across the shared edge): one contact, one age,
    // as fix wall/gran carries its contact history across coplanar triangles.
    void inherit(int i, const std::vector<Contact>& old, Contact& fresh) const;

private:
    std::string add(int w, LAMMPS_NS::FixWallGran* wall, LAMMPS_NS::Atom* atom, const FixConfig& cfg,
                    const std::vector<double>& conductivity, bool contact_model);
    std::vector<Wall> walls_;
    std::vector<std::vector<MeshHit>> hits_;  // per owned atom, this thermal step
};

}  // namespace ibd::lig
