// fix ibd/superquadric: walls and the area correction (docs/contacts.md, "Walls").
//
// Every fix wall/gran defined before this fix is a wall of the ledger (f_ID[14 + w]). A wall
// exchanges heat when it has a temperature: `wall_temperature FIXID T` (which overrides), the
// wall's own `temperature` (primitive walls) or its meshes' `temperature` (fix mesh/surface, the
// mesh property Temp, read as fix heat/gran does). A mesh wall whose mesh has none must be named
// `wall_temperature FIXID T|adiabatic`, so that no heated mesh is silently adiabatic.
// Triangles are found as fix wall/gran finds them (each mesh's own neighbour list and
// TriMesh::resolveTriSphereContactBary, which reports a contact on an edge or corner that two
// coplanar triangles share only once); one contact per touching triangle.
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "atom.h"
#include "force.h"
#include "liggghts/contact_pairs.hpp"
#include "liggghts/fix_ibd_superquadric.h"
#include "liggghts/wall_keys.hpp"
#include "fix_mesh_surface.h"
#include "fix_neighlist_mesh.h"
#include "fix_property_global.h"
#include "fix_wall_gran.h"
#include "modify.h"
#include "pair_gran.h"
#include "primitive_wall.h"
#include "tri_mesh.h"

using namespace LAMMPS_NS;

bool FixIbdSuperquadric::Wall::thermal() const {
    return std::any_of(surfaces.begin(), surfaces.end(), [](const WallSurface& s) { return s.thermal; });
}

// Constructor: the walls of the deck so far fix the length of the global vector.
void FixIbdSuperquadric::count_walls() {
    walls_.clear();
    for (int f = 0; f < modify->nfix; ++f) {
        if (std::strncmp(modify->fix[f]->style, "wall/gran", 9) != 0) continue;
        if (static_cast<int>(walls_.size()) == ibd::lig::kMaxWalls)
            fail("at most " + std::to_string(ibd::lig::kMaxWalls) + " fix wall/gran before this fix");
        walls_.push_back({modify->fix[f]->id, nullptr, nullptr, {}});
    }
    wall_J_.assign(walls_.size(), 0.0);
}

// init(): each wall's surfaces, temperatures and conductivities (walls may have been re-made).
void FixIbdSuperquadric::resolve_walls() {
    for (const auto& [wid, t] : cfg_.wall_temperatures) {
        const int ifix = modify->find_fix(wid.c_str());
        if (ifix < 0) fail("keyword 'wall_temperature': no fix with ID '" + wid + "'");
        if (std::strncmp(modify->fix[ifix]->style, "wall/gran", 9) != 0)
            fail("keyword 'wall_temperature': fix '" + wid + "' is not a fix wall/gran");
        if (std::none_of(walls_.begin(), walls_.end(), [&](const Wall& w) { return w.id == wid; }))
            fail("keyword 'wall_temperature': fix wall/gran '" + wid +
                 "' is defined after this fix (define walls before fix ibd/superquadric)");
    }
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        const int ifix = modify->find_fix(walls_[w].id.c_str());
        walls_[w].fix = nullptr;
        walls_[w].primitive = nullptr;
        walls_[w].surfaces.clear();
        if (ifix >= 0 && std::strncmp(modify->fix[ifix]->style, "wall/gran", 9) == 0)
            add_wall(static_cast<int>(w), static_cast<FixWallGran*>(modify->fix[ifix]));
    }
    const bool thermal = std::any_of(walls_.begin(), walls_.end(), [](const Wall& w) { return w.thermal(); });
    if (thermal && !model_) {
        for (const Wall& w : walls_)
            if (w.thermal())
                fail("fix wall/gran '" + w.id +
                     "' has a temperature but contact_model is none, so no heat would pass it: give "
                     "contact_model (liggghts is fix heat/gran's) or 'wall_temperature " + w.id + " adiabatic'");
    }
}

// Temperature and conductivity of wall w (fix `wall`): an override of wall_temperature, else the
// wall's own temperature, per mesh for a mesh wall.
void FixIbdSuperquadric::add_wall(int w, FixWallGran* wall) {
    Wall& out = walls_[w];
    out.fix = wall;
    const auto given = std::find_if(cfg_.wall_temperatures.begin(), cfg_.wall_temperatures.end(),
                                    [&](const auto& p) { return p.first == out.id; });
    const bool overridden = given != cfg_.wall_temperatures.end();
    auto conductivity = [&](int type, const std::string& what) {
        if (type < 1 || type > atom->ntypes || !(conductivity_[type - 1] > 0))
            fail("keyword 'wall_temperature': " + what + " has atom type " + std::to_string(type) +
                 " without a thermalConductivity > 0");
        return conductivity_[type - 1];
    };
    if (!wall->is_mesh_wall()) {
        out.primitive = wall->primitiveWall();
        bool has = false, unique = true;
        double own = 0;
        wall->wall_temperature_unique(has, unique, own);
        WallSurface s;
        s.thermal = overridden ? given->second != ibd::lig::kAdiabaticWall : has && own > 0;
        s.temperature = overridden ? given->second : own;
        if (s.thermal && out.primitive) s.k = conductivity(wall->atom_type_wall(), "wall '" + out.id + "'");
        s.thermal = s.thermal && out.primitive;
        out.surfaces.push_back(s);
        return;
    }
    if (wall->n_meshes() > ibd::lig::kMaxMeshes)
        fail("fix wall/gran '" + out.id + "': at most " + std::to_string(ibd::lig::kMaxMeshes) + " meshes");
    for (int m = 0; m < wall->n_meshes(); ++m) {
        FixMeshSurface* mesh = wall->mesh_list()[m];
        WallSurface s;
        s.mesh = mesh;
        ScalarContainer<double>* temp = mesh->triMesh()->prop().getGlobalProperty<ScalarContainer<double>>("Temp");
        if (overridden) {
            s.thermal = given->second != ibd::lig::kAdiabaticWall;
            s.temperature = given->second;
        } else if (temp) {
            s.thermal = true;
            s.temperature = (*temp)(0);
        } else if (model_) {
            fail("keyword 'wall_temperature': mesh '" + std::string(mesh->id) + "' of fix wall/gran '" + out.id +
                 "' has no temperature: give the mesh 'temperature T', or 'wall_temperature " + out.id +
                 " T' or 'wall_temperature " + out.id + " adiabatic'");
        }
        if (s.thermal && !(s.temperature > 0))
            fail("fix mesh/surface '" + std::string(mesh->id) + "': temperature " + std::to_string(s.temperature) +
                 " must be > 0 K");
        if (s.thermal) s.k = conductivity(mesh->atomTypeWall(), "mesh '" + std::string(mesh->id) + "'");
        out.surfaces.push_back(s);
    }
}

// Before the contacts of a thermal step: every owned particle's overlaps with the triangles of
// thermal meshes, as fix wall/gran computes them (owned and ghost triangles, the mesh's own
// neighbour list; a triangle seen twice, as owned and as ghost, counts once: find_contacts keeps
// one contact per key).
void FixIbdSuperquadric::find_mesh_hits() {
    const int nlocal = atom->nlocal;
    mesh_hits_.assign(nlocal, {});
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        for (std::size_t m = 0; m < walls_[w].surfaces.size(); ++m) {
            const WallSurface& s = walls_[w].surfaces[m];
            if (!s.mesh || !s.thermal) continue;
            TriMesh* mesh = s.mesh->triMesh();
            FixNeighlistMesh* list = s.mesh->meshNeighlist();
            if (!list) continue;
            const int ntri = mesh->sizeLocal() + mesh->sizeGhost();
            for (int t = 0; t < ntri; ++t) {
                for (const int i : list->get_contact_list(t)) {
                    if (i >= nlocal || !solvers_[i]) continue;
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
                    if (!bodies_->triangle_touches(i, mesh, hit)) continue;
                    ibd::lig::add_mesh_hit(mesh_hits_[i], hit, atom->radius[i]);
                }
            }
        }
    }
}

// Contact point (offset from the centre of i) and area of atom i against the wall surface
// `wall` (`hit` indexes mesh_hits_[i] for a triangle, -1 for a primitive wall).
double FixIbdSuperquadric::wall_geometry(int i, Partner wall, int hit, ibd::lig::Offset& offset) const {
    const ibd::lig::WallKey k = wall.surface();
    const WallSurface& surface = walls_[k.wall].surfaces[k.mesh];
    if (k.triangle < 0)
        return bodies_->wall_geometry(i, walls_[k.wall].primitive, walls_[k.wall].fix->atom_type_wall(), area_rule_,
                                      offset);
    return bodies_->triangle_geometry(i, surface.mesh->triMesh(), mesh_hits_[i][hit], surface.mesh->atomTypeWall(),
                                      area_rule_, offset);
}

// The wall side of a contact (contact_exchange.hpp) with the surface's conductivity and temperature.
ibd::ContactSide FixIbdSuperquadric::wall_side(Partner wall, const ibd::lig::ContactSlot& own) const {
    const ibd::lig::WallKey k = wall.surface();
    const WallSurface& s = walls_[k.wall].surfaces[k.mesh];
    return ibd::lig::wall_side(s.k, s.temperature, own);
}

// A new triangle contact continues the contact of a coplanar neighbour triangle of the same mesh
// that the particle just left (it rolled across the shared edge): one contact, one age, as
// fix wall/gran carries its contact history across coplanar triangles.
void FixIbdSuperquadric::inherit_mesh_history(int i, const std::vector<Contact>& contacts, Contact& c) const {
    const ibd::lig::WallKey k = c.partner.surface();
    TriMesh* mesh = walls_[k.wall].surfaces[k.mesh].mesh->triMesh();
    for (const Contact& old : contacts) {
        if (!old.partner.is_wall() || old.partner == c.partner) continue;
        const ibd::lig::WallKey o = old.partner.surface();
        if (o.wall != k.wall || o.mesh != k.mesh || o.triangle < 0) continue;
        const bool still = std::any_of(mesh_hits_[i].begin(), mesh_hits_[i].end(),
                                       [&](const MeshHit& h) { return h.surface == old.partner; });
        if (still || mesh->map(static_cast<int>(o.triangle), 0) < 0) continue;
        if (mesh->areCoplanarNodeNeighs(static_cast<int>(o.triangle), static_cast<int>(k.triangle))) {
            c.history = old.history;
            return;
        }
    }
}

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
