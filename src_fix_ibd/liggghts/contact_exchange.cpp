// ContactExchange (contact_exchange.hpp): contacts, patches and slots of fix ibd/superquadric.
#include "liggghts/contact_exchange.hpp"

#include <cmath>

#include "liggghts/contact_pairs.hpp"

namespace ibd::lig {

void ContactExchange::resize(std::size_t atoms) {
    contacts_.resize(atoms);
    patches_.resize(atoms);
    partner_index_.resize(atoms);
    slots_.resize(atoms);
}

void ContactExchange::move(int from, int to) {
    contacts_[to] = std::move(contacts_[from]);
    contacts_[from].clear();
}

void ContactExchange::update(int i, const Touching& touching, double now, double dt, const ParticleSolver& body,
                             const Quaternion& q, const Geometry& geometry, const Inherit& inherit) {
    std::vector<Contact> next;
    patches_[i].clear();
    partner_index_[i].clear();
    for (const auto& [partner, j] : touching) {
        Contact c;
        c.partner = partner;
        bool known = false;
        for (Contact& old : contacts_[i])
            if (old.partner == partner) c.history = old.history, c.patch = std::move(old.patch), known = true;
        if (!known && partner.is_triangle()) inherit(contacts_[i], c);
        Offset offset;
        const double area = geometry(partner, j, offset);
        c.history.update(now, area);
        fill_slot(i, static_cast<int>(next.size()), c, body, q, offset, area, c.history.effective_age(now + 0.5 * dt));
        next.push_back(std::move(c));
        partner_index_[i].push_back(j);
    }
    contacts_[i] = std::move(next);
}

// Slot c of owned atom i: this side's patch around the contact point.
void ContactExchange::fill_slot(int i, int c, Contact& contact, const ParticleSolver& body, const Quaternion& q,
                                const Offset& offset, double area, double age) {
    const std::array<double, 3> p = to_body(q, offset);
    patches_[i].push_back(contact.patch.patch(body, {p[0], p[1], p[2]}, std::sqrt(area / kPairPi),
                                              settings_.model->patch_rule(), settings_.reuse));
    const ContactPatch& patch = patches_[i].back();
    // Under Crank-Nicolson a held rate swings the patch cells by up to twice forward Euler's
    // change, and an extrapolating probe reads more than the cells swing: the exchange bound sees
    // the capacity per unit of what the probe reads (docs/contacts.md, "Explicit coupling and the
    // scheme").
    const double swing = settings_.rings ? 2 * probe_gain(patch) : 1.0;
    if (!patch.whole_body) body.request_cells(patch.probe_cells);
    ContactSlot slot;
    slot.partner = contact.partner;  // patch_T: read_patch_temperatures
    slot.k = body.material().k;
    slot.alpha = body.material().diffusivity();
    slot.patch_radius = patch.equivalent_radius;
    slot.heat_capacity = contact.patch.heat_capacity() / swing;
    slot.area = area;
    slot.age = age;
    slot.inverse_area = patch.inverse_area;
    slot.cell_depth = patch.cell_depth;
    slots_[i].set(c, slot);
}

void ContactExchange::read_patch_temperatures(int i, const ParticleSolver& body) {
    const int n = slots_[i].size();  // set(c, ...) makes the count c + 1: in order, n again
    for (int c = 0; c < n; ++c) {
        ContactSlot slot = slots_[i][c];
        slot.patch_T = patch_temperature(body, patches_[i][c]);
        slots_[i].set(c, slot);
    }
}

// A pair counts only when each side lists the other.
void ContactExchange::evaluate(int i, long tag, double dt, const WallSide& wall_side, std::vector<double>& wall_J,
                               ContactBound& bound, std::vector<PointSource>& sources) const {
    const ContactModel& model = *settings_.model;
    for (std::size_t c = 0; c < contacts_[i].size(); ++c) {
        const ContactSlot& own = slots_[i][static_cast<int>(c)];
        const Partner partner = contacts_[i][c].partner;
        if (partner.is_wall()) {  // a wall surface: side 2
            const ContactHeat h = model.evaluate(own.geometry(dt), own.side(), wall_side(partner, own));
            bound.add(h);
            add_patch_sources(patches_[i][c], h.q1, sources);
            wall_J[partner.surface().wall] += h.q1 * dt;
            continue;
        }
        const ContactSlot* other = slots_[partner_index_[i][c]].find(Partner::atom(tag));
        if (!other) continue;
        const bool first = tag < partner.tag();
        const ContactSlot& s1 = first ? own : *other;
        const ContactSlot& s2 = first ? *other : own;
        const ContactHeat h = model.evaluate(s1.geometry(dt), s1.side(), s2.side());
        bound.add(h);
        add_patch_sources(patches_[i][c], first ? h.q1 : -h.q1, sources);
    }
}

}  // namespace ibd::lig
