// ThermalWalls (thermal_walls.hpp). A wall exchanges heat when it has a temperature:
// `wall_temperature FIXID T` (which overrides), the wall's own `temperature` (primitive walls) or
// its meshes' `temperature` (fix mesh/surface, the mesh property Temp, read as fix heat/gran
// does). A mesh wall whose mesh has none must be named `wall_temperature FIXID T|adiabatic`, so
// that no heated mesh is silently adiabatic. Triangles are found as fix wall/gran finds them
// (each mesh's own neighbour list and TriMesh::resolveTriSphereContactBary, which reports a
// contact on an edge or corner that two coplanar triangles share only once); one contact per
// touching triangle.
#include "liggghts/thermal_walls.hpp"

#include <algorithm>
#include <cstring>

#include "atom.h"
#include "fix_mesh_surface.h"
#include "fix_neighlist_mesh.h"
#include "fix_wall_gran.h"
#include "modify.h"
#include "primitive_wall.h"
#include "tri_mesh.h"

namespace ibd::lig {

using namespace LAMMPS_NS;

bool ThermalWalls::Wall::thermal() const {
    return std::any_of(surfaces.begin(), surfaces.end(), [](const Surface& s) { return s.thermal; });
}

std::string ThermalWalls::count(Modify* modify) {
    walls_.clear();
    for (int f = 0; f < modify->nfix; ++f) {
        if (std::strncmp(modify->fix[f]->style, "wall/gran", 9) != 0) continue;
        if (static_cast<int>(walls_.size()) == kMaxWalls)
            return "at most " + std::to_string(kMaxWalls) + " fix wall/gran before this fix";
        walls_.push_back({modify->fix[f]->id, nullptr, nullptr, {}});
    }
    return "";
}

std::string ThermalWalls::resolve(Modify* modify, Atom* atom, const FixConfig& cfg,
                                  const std::vector<double>& conductivity, bool contact_model) {
    for (const auto& [wid, t] : cfg.wall_temperatures) {
        const int ifix = modify->find_fix(wid.c_str());
        if (ifix < 0) return "keyword 'wall_temperature': no fix with ID '" + wid + "'";
        if (std::strncmp(modify->fix[ifix]->style, "wall/gran", 9) != 0)
            return "keyword 'wall_temperature': fix '" + wid + "' is not a fix wall/gran";
        if (std::none_of(walls_.begin(), walls_.end(), [&](const Wall& w) { return w.id == wid; }))
            return "keyword 'wall_temperature': fix wall/gran '" + wid +
                   "' is defined after this fix (define walls before fix ibd/superquadric)";
    }
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        const int ifix = modify->find_fix(walls_[w].id.c_str());
        walls_[w].fix = nullptr;
        walls_[w].primitive = nullptr;
        walls_[w].surfaces.clear();
        if (ifix >= 0 && std::strncmp(modify->fix[ifix]->style, "wall/gran", 9) == 0)
            if (const std::string bad = add(static_cast<int>(w), static_cast<FixWallGran*>(modify->fix[ifix]), atom,
                                            cfg, conductivity, contact_model);
                !bad.empty())
                return bad;
    }
    if (!contact_model)
        for (const Wall& w : walls_)
            if (w.thermal())
                return "fix wall/gran '" + w.id +
                       "' has a temperature but contact_model is none, so no heat would pass it: give "
                       "contact_model (liggghts is fix heat/gran's) or 'wall_temperature " + w.id + " adiabatic'";
    return "";
}

// Temperature and conductivity of wall w (fix `wall`): an override of wall_temperature, else the
// wall's own temperature, per mesh for a mesh wall.
std::string ThermalWalls::add(int w, FixWallGran* wall, Atom* atom, const FixConfig& cfg,
                              const std::vector<double>& conductivity, bool contact_model) {
    Wall& out = walls_[w];
    out.fix = wall;
    const auto given = std::find_if(cfg.wall_temperatures.begin(), cfg.wall_temperatures.end(),
                                    [&](const auto& p) { return p.first == out.id; });
    const bool overridden = given != cfg.wall_temperatures.end();
    std::string why;
    auto conductivity_of = [&](int type, const std::string& what) {
        if (type < 1 || type > atom->ntypes || !(conductivity[type - 1] > 0)) {
            why = "keyword 'wall_temperature': " + what + " has atom type " + std::to_string(type) +
                  " without a thermalConductivity > 0";
            return 0.0;
        }
        return conductivity[type - 1];
    };
    if (!wall->is_mesh_wall()) {
        out.primitive = wall->primitiveWall();
        bool has = false, unique = true;
        double own = 0;
        wall->wall_temperature_unique(has, unique, own);
        Surface s;
        s.thermal = overridden ? given->second != kAdiabaticWall : has && own > 0;
        s.temperature = overridden ? given->second : own;
        if (s.thermal && out.primitive) s.k = conductivity_of(wall->atom_type_wall(), "wall '" + out.id + "'");
        if (!why.empty()) return why;
        s.thermal = s.thermal && out.primitive;
        out.surfaces.push_back(s);
        return "";
    }
    if (wall->n_meshes() > kMaxMeshes)
        return "fix wall/gran '" + out.id + "': at most " + std::to_string(kMaxMeshes) + " meshes";
    for (int m = 0; m < wall->n_meshes(); ++m) {
        FixMeshSurface* mesh = wall->mesh_list()[m];
        Surface s;
        s.mesh = mesh;
        ScalarContainer<double>* temp = mesh->triMesh()->prop().getGlobalProperty<ScalarContainer<double>>("Temp");
        if (overridden) {
            s.thermal = given->second != kAdiabaticWall;
            s.temperature = given->second;
        } else if (temp) {
            s.thermal = true;
            s.temperature = (*temp)(0);
        } else if (contact_model) {
            return "keyword 'wall_temperature': mesh '" + std::string(mesh->id) + "' of fix wall/gran '" + out.id +
                   "' has no temperature: give the mesh 'temperature T', or 'wall_temperature " + out.id +
                   " T' or 'wall_temperature " + out.id + " adiabatic'";
        }
        if (s.thermal && !(s.temperature > 0))
            return "fix mesh/surface '" + std::string(mesh->id) + "': temperature " + std::to_string(s.temperature) +
                   " must be > 0 K";
        if (s.thermal) s.k = conductivity_of(mesh->atomTypeWall(), "mesh '" + std::string(mesh->id) + "'");
        if (!why.empty()) return why;
        out.surfaces.push_back(s);
    }
    return "";
}

// Owned and ghost triangles, the mesh's own neighbour list; a triangle seen twice, as owned and
// as ghost, counts once (the fix keeps one contact per partner).
void ThermalWalls::find_mesh_hits(Atom* atom, const std::function<bool(int)>& has_body, const ThermalBodies& bodies) {
    const int nlocal = atom->nlocal;
    hits_.assign(nlocal, {});
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        for (std::size_t m = 0; m < walls_[w].surfaces.size(); ++m) {
            const Surface& s = walls_[w].surfaces[m];
            if (!s.mesh || !s.thermal) continue;
            TriMesh* mesh = s.mesh->triMesh();
            FixNeighlistMesh* list = s.mesh->meshNeighlist();
            if (!list) continue;
            const int ntri = mesh->sizeLocal() + mesh->sizeGhost();
            for (int t = 0; t < ntri; ++t) {
                for (const int i : list->get_contact_list(t)) {
                    if (i >= nlocal || !has_body(i)) continue;
                    double to_wall[3], bary[3];
                    int barysign = 0;
                    const double gap = mesh->resolveTriSphereContactBary(i, t, atom->radius[i], atom->x[i], to_wall,
                                                                         bary, barysign, true);
                    if (!(gap < 0)) continue;
                    MeshHit hit;
                    hit.surface = Partner::wall({static_cast<int>(w), static_cast<int>(m), mesh->id(t)});
                    hit.tri = t;
                    hit.to_wall = {to_wall[0], to_wall[1], to_wall[2]};
                    hit.overlap = -gap;
                    if (!bodies.triangle_touches(i, mesh, hit)) continue;
                    add_mesh_hit(hits_[i], hit, atom->radius[i]);
                }
            }
        }
    }
}

void ThermalWalls::touching(int i, Atom* atom, const ThermalBodies& bodies, ContactExchange::Touching& out) const {
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        if (!walls_[w].primitive || !walls_[w].surfaces[0].thermal) continue;
        double v[3] = {0, 0, 0};
        if (walls_[w].primitive->resolveContact(atom->x[i], atom->radius[i], v) < 0 &&
            bodies.wall_touches(i, walls_[w].primitive))
            out.emplace_back(Partner::wall({static_cast<int>(w), 0, -1}), -1);
    }
    for (std::size_t h = 0; h < hits_[i].size(); ++h) out.emplace_back(hits_[i][h].surface, static_cast<int>(h));
}

double ThermalWalls::geometry(int i, Partner wall, int hit, const ThermalBodies& bodies, const AreaRule& rule,
                              Offset& offset) const {
    const WallKey k = wall.surface();
    const Surface& surface = walls_[k.wall].surfaces[k.mesh];
    if (k.triangle < 0)
        return bodies.wall_geometry(i, walls_[k.wall].primitive, walls_[k.wall].fix->atom_type_wall(), rule, offset);
    return bodies.triangle_geometry(i, surface.mesh->triMesh(), hits_[i][hit], surface.mesh->atomTypeWall(), rule,
                                    offset);
}

ContactSide ThermalWalls::side(Partner wall, const ContactSlot& own) const {
    const WallKey k = wall.surface();
    const Surface& s = walls_[k.wall].surfaces[k.mesh];
    return wall_side(s.k, s.temperature, own);
}

void ThermalWalls::inherit(int i, const std::vector<Contact>& contacts, Contact& c) const {
    const WallKey k = c.partner.surface();
    TriMesh* mesh = walls_[k.wall].surfaces[k.mesh].mesh->triMesh();
    for (const Contact& old : contacts) {
        if (!old.partner.is_wall() || old.partner == c.partner) continue;
        const WallKey o = old.partner.surface();
        if (o.wall != k.wall || o.mesh != k.mesh || o.triangle < 0) continue;
        const bool still = std::any_of(hits_[i].begin(), hits_[i].end(),
                                       [&](const MeshHit& h) { return h.surface == old.partner; });
        if (still || mesh->map(static_cast<int>(o.triangle), 0) < 0) continue;
        if (mesh->areCoplanarNodeNeighs(static_cast<int>(o.triangle), static_cast<int>(k.triangle))) {
            c.history = old.history;
            return;
        }
    }
}

}  // namespace ibd::lig
