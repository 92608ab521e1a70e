// Contact exchange of fix ibd/superquadric (docs/contacts.md), without LIGGGHTS: who a contact's
// partner is (an atom or a wall surface), what one side of a contact tells the other (a slot),
// and the double layouts in which slots travel to ghosts (forward communication) and contacts
// travel with their atom (exchange, restart). Typed everywhere; doubles only where packed.
#pragma once
#include <algorithm>
#include <array>
#include <functional>
#include <utility>
#include <vector>

#include "ibd/contact.hpp"
#include "liggghts/restart_record.hpp"
#include "liggghts/wall_keys.hpp"

namespace ibd::lig {

constexpr int kMaxContacts = 16;  // contacts per particle

// The partner of a contact: an atom by its tag, or a wall surface (WallKey). Its key (wall_keys.hpp)
// is the packed form, and orders a particle's contacts (walls first, then atoms by tag).
class Partner {
public:
    enum class Kind { Atom, Wall };
    Partner() = default;
    static Partner atom(long tag) { return Partner(tag); }
    static Partner wall(const WallKey& surface) { return Partner(wall_key(surface)); }
    static Partner from_key(long key) { return Partner(key); }
    Kind kind() const { return is_wall_key(key_) ? Kind::Wall : Kind::Atom; }
    bool is_wall() const { return kind() == Kind::Wall; }
    bool is_triangle() const { return is_wall() && surface().triangle >= 0; }
    long tag() const { return key_; }                          // Kind::Atom
    WallKey surface() const { return decode_wall_key(key_); }  // Kind::Wall
    long key() const { return key_; }
    friend bool operator==(Partner a, Partner b) { return a.key_ == b.key_; }
    friend bool operator!=(Partner a, Partner b) { return a.key_ != b.key_; }
    friend bool operator<(Partner a, Partner b) { return a.key_ < b.key_; }

private:
    explicit Partner(long key) : key_(key) {}
    long key_ = 0;
};

// What a partner's owner needs of one side of a contact: its patch (ContactPatch) around the
// contact point, the contact's area and age. Filled by the side's owner each thermal step.
struct ContactSlot {
    Partner partner;
    double patch_T = 0;        // patch temperature, K
    double k = 0;              // W/(m K)
    double alpha = 0;          // m^2/s
    double patch_radius = 0;   // equivalent radius of the patch, m
    double heat_capacity = 0;  // J/K, per unit of what the probe reads (bounds the exchange)
    double area = 0;           // contact area, m^2
    double age = 0;            // effective age at the middle of the step, s
    double inverse_area = 0;   // ContactPatch::inverse_area, 1/m^2
    double cell_depth = 0;     // ContactPatch::cell_depth, m

    ContactSide side() const { return {k, alpha, patch_T, patch_radius, heat_capacity, inverse_area, cell_depth}; }
    ContactGeometry geometry(double dt) const { return {area, age, dt}; }

    // Packed: partner key, patch_T, k, alpha, patch_radius, heat_capacity, area, age,
    // inverse_area, cell_depth (the forward-communication layout; keys are exact as doubles).
    static constexpr int kDoubles = 10;
    void pack(double* out) const {
        const double v[kDoubles] = {static_cast<double>(partner.key()), patch_T, k, alpha, patch_radius,
                                    heat_capacity, area, age, inverse_area, cell_depth};
        std::copy(v, v + kDoubles, out);
    }
    static ContactSlot unpack(const double* in) {
        ContactSlot s;
        s.partner = Partner::from_key(static_cast<long>(in[0]));
        s.patch_T = in[1], s.k = in[2], s.alpha = in[3], s.patch_radius = in[4], s.heat_capacity = in[5];
        s.area = in[6], s.age = in[7], s.inverse_area = in[8], s.cell_depth = in[9];
        return s;
    }
};

// The wall side of a contact: the surface's conductivity and temperature, the particle's alpha
// and patch radius from its own slot; infinite heat capacity (a wall does not warm), 1e100 J/K
// keeping the exchange bound that of the particle's patch alone; no grid behind it.
inline ContactSide wall_side(double k, double temperature, const ContactSlot& own) {
    return ContactSide{k, own.alpha, temperature, own.patch_radius, 1e100};
}

// One atom's slots (owned or ghost), in the order of its contacts.
class ContactSlots {
public:
    // Packed: count, then kMaxContacts slots (those past the count are zero).
    static constexpr int kColumns = 1 + kMaxContacts * ContactSlot::kDoubles;
    void clear() { count_ = 0; }
    void set(int c, const ContactSlot& s) { slots_[c] = s, count_ = c + 1; }  // c <= size()
    int size() const { return count_; }
    const ContactSlot& operator[](int c) const { return slots_[c]; }
    // The slot describing the contact with `p`, or null.
    const ContactSlot* find(Partner p) const {
        for (int c = 0; c < count_; ++c)
            if (slots_[c].partner == p) return &slots_[c];
        return nullptr;
    }
    void pack(double* out) const {
        std::fill(out, out + kColumns, 0.0);
        out[0] = count_;
        for (int c = 0; c < count_; ++c) slots_[c].pack(out + 1 + c * ContactSlot::kDoubles);
    }
    void unpack(const double* in) {
        count_ = std::clamp(static_cast<int>(in[0]), 0, kMaxContacts);
        for (int c = 0; c < count_; ++c) slots_[c] = ContactSlot::unpack(in + 1 + c * ContactSlot::kDoubles);
    }

private:
    int count_ = 0;
    std::array<ContactSlot, kMaxContacts> slots_{};
};

// A contact of an owned particle: its partner, the area history that travels with the atom, and
// this side's patch (contact_reuse; not migrated).
struct Contact {
    Partner partner;
    ContactHistory history;
    ContactPatchCache patch;
};

// The contact block of the per-atom record (restart_record.hpp): count, then kMaxContacts
// records of partner key and packed history (those past the count are zero).
constexpr int kContactRecord = record::kContactRecord;
constexpr int kContactBlock = record::contact_block(kMaxContacts);

inline void pack_contacts(const std::vector<Contact>& contacts, double* block) {
    std::fill(block, block + kContactBlock, 0.0);
    block[0] = static_cast<double>(contacts.size());
    for (std::size_t c = 0; c < contacts.size(); ++c) {
        block[1 + c * kContactRecord] = static_cast<double>(contacts[c].partner.key());
        contacts[c].history.pack(block + 2 + c * kContactRecord);
    }
}

// `block` passed restart_record's check (its count is within kMaxContacts).
inline std::vector<Contact> unpack_contacts(const double* block) {
    std::vector<Contact> out;
    for (int c = 0; c < static_cast<int>(block[0]); ++c) {
        Contact k;
        k.partner = Partner::from_key(static_cast<long>(block[1 + c * kContactRecord]));
        k.history.unpack(block + 2 + c * kContactRecord);
        out.push_back(k);
    }
    return out;
}

// A particle's overlap with one triangle of a mesh wall this thermal step.
struct MeshHit {
    Partner surface;                   // a triangle
    int tri = 0;                       // local index in the mesh
    std::array<double, 3> to_wall{};   // centre to the nearest triangle point (LIGGGHTS' delta)
    double overlap = 0;
};

// A particle on an edge or vertex that several triangles of one mesh share touches them all at
// the same point (the hub of a disc: dozens of triangles): that is one contact, kept under the
// lowest triangle id. Triangles touched at distinct points (a bed resting in the fold of two
// facets) stay separate contacts, as fix wall/gran counts them.
inline void add_mesh_hit(std::vector<MeshHit>& hits, const MeshHit& hit, double radius) {
    const WallKey k = hit.surface.surface();
    const double same = 1e-9 * radius;
    for (MeshHit& other : hits) {
        const WallKey o = other.surface.surface();
        if (o.wall != k.wall || o.mesh != k.mesh) continue;
        double d2 = 0;
        for (int d = 0; d < 3; ++d) d2 += (other.to_wall[d] - hit.to_wall[d]) * (other.to_wall[d] - hit.to_wall[d]);
        if (d2 > same * same) continue;
        if (other.surface < hit.surface) other = hit;  // keys are negative: the larger has the lower triangle id
        return;
    }
    hits.push_back(hit);
}

// This run's contact evaluations and those the exchange bound limited (ContactHeat::stretch;
// docs/contacts.md, "Explicit coupling and the scheme").
struct ContactBound {
    double evaluations = 0, bounded = 0, worst = 1;
    void add(const ContactHeat& h) {
        evaluations += 1;
        if (h.stretch > 1 && h.q1 != 0) bounded += 1, worst = std::max(worst, h.stretch);
    }
};

using Offset = std::array<double, 3>;

// The per-atom contact state of the fix, three phases per thermal step: each owner lists its
// touching partners and update() fills its slots; ghosts receive them (pack / unpack of
// ContactSlots); evaluate() gives each owner its contact heat, both owners of a pair evaluating
// the model on the same two slots in the same order (side 1 = lower tag, geometry from side 1),
// so that the heat into one is bitwise the heat out of the other. Indices are the fix's atom
// indices (owned first, then ghosts); contacts are kept for owned atoms only.
class ContactExchange {
public:
    // (partner, index): the partner atom's index (owned or ghost), a mesh hit's, or -1.
    using Touching = std::vector<std::pair<Partner, int>>;
    // Area of owned atom i's contact with a partner (given its index) and the contact point's
    // offset from i's centre (world frame).
    using Geometry = std::function<double(Partner, int index, Offset& offset)>;
    // A new triangle contact may continue a contact of the old list (fix wall/gran's history
    // across coplanar triangles).
    using Inherit = std::function<void(const std::vector<Contact>& old, Contact& fresh)>;
    // The wall's side of owned atom i's contact with a wall surface.
    using WallSide = std::function<ContactSide(Partner wall, const ContactSlot& own)>;

    struct Settings {
        const ContactModel* model = nullptr;
        double reuse = 0;    // contact_reuse F (FixConfig): a patch is kept while its point moves less
        bool rings = false;  // the scheme's stiff modes flip sign (Crank-Nicolson)
    };
    void configure(const Settings& s) { settings_ = s; }

    void resize(std::size_t atoms);
    void move(int from, int to);  // atom `from` moves into slot `to`
    void forget(int i) { contacts_[i].clear(); }
    const std::vector<Contact>& contacts(int i) const { return contacts_[i]; }
    void set_contacts(int i, std::vector<Contact> c) { contacts_[i] = std::move(c); }
    ContactSlots& slots(int i) { return slots_[i]; }

    // Phase 1 for owned atom i with body `body` at orientation q: the new contact list
    // (histories carried over by partner), its patches and slots; `touching` sorted by partner.
    // The patches' probe cells are requested from the body (ParticleSolver::request_cells);
    // read_patch_temperatures then fills the slots' patch temperatures, once the owner of the
    // bodies has gathered the requested cells of fields a device holds.
    void update(int i, const Touching& touching, double now, double dt, const ParticleSolver& body,
                const Quaternion& q, const Geometry& geometry, const Inherit& inherit);
    void read_patch_temperatures(int i, const ParticleSolver& body);
    // Phase 3 for owned atom i (tag): the patch sources of its contacts; heat through walls into
    // wall_J[wall] (J), evaluations into `bound`.
    void evaluate(int i, long tag, double dt, const WallSide& wall_side, std::vector<double>& wall_J,
                  ContactBound& bound, std::vector<PointSource>& sources) const;

private:
    void fill_slot(int i, int c, Contact& contact, const ParticleSolver& body, const Quaternion& q,
                   const Offset& offset, double area, double age);
    Settings settings_;
    std::vector<std::vector<Contact>> contacts_;     // per owned atom, sorted by partner
    std::vector<std::vector<ContactPatch>> patches_;  // this step's patches, as contacts_
    std::vector<std::vector<int>> partner_index_;     // this step's partner index (owned/ghost)
    std::vector<ContactSlots> slots_;                 // per atom, ghosts included
};

}  // namespace ibd::lig
