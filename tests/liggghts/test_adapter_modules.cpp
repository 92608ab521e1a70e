// The LIGGGHTS-free modules of the adapter: contact exchange (typed slots, partners, the packed
// layouts of forward communication and restart), the sphere host's orientation, and the global
// vector's ledger totals.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "ibd/boundary.hpp"
#include "ibd/solver.hpp"
#include "liggghts/contact_exchange.hpp"
#include "liggghts/ledger_totals.hpp"
#include "liggghts/orientation.hpp"
#include "test_metrics.hpp"

namespace lig = ibd::lig;

namespace {

lig::ContactSlot sample_slot(long key) {
    lig::ContactSlot s;
    s.partner = lig::Partner::from_key(key);
    s.patch_T = 312.5, s.k = 1.7, s.alpha = 3e-7, s.patch_radius = 2e-4, s.heat_capacity = 1.25e-3;
    s.area = 1.5e-8, s.age = 0.031, s.inverse_area = 4e6, s.cell_depth = 1e-4;
    return s;
}

}  // namespace

// The forward-communication layout (10 doubles per slot) is that of the fix before the slots
// were typed: key, patch T, k, alpha, radius, capacity, area, age, inverse area, cell depth.
TEST(ContactSlot, RoundTripThroughTheDoubleLayout) {
    const lig::ContactSlot s = sample_slot(123456789);
    double d[lig::ContactSlot::kDoubles];
    s.pack(d);
    const double expected[lig::ContactSlot::kDoubles] = {123456789, 312.5, 1.7, 3e-7, 2e-4, 1.25e-3, 1.5e-8, 0.031, 4e6, 1e-4};
    for (int k = 0; k < lig::ContactSlot::kDoubles; ++k) EXPECT_EQ(d[k], expected[k]) << k;
    const lig::ContactSlot back = lig::ContactSlot::unpack(d);
    EXPECT_EQ(back.partner, s.partner);
    const ibd::ContactSide a = back.side(), b = s.side();
    EXPECT_EQ(a.k, b.k);
    EXPECT_EQ(a.t_near, b.t_near);
    // The side as the untyped fix read it from a slot's doubles s (key at s[0]):
    // ContactSide{s[2], s[3], s[1], s[4], s[5], s[8], s[9]}, geometry {s[6], s[7], dt}.
    EXPECT_EQ(a.k, d[2]);
    EXPECT_EQ(a.alpha, d[3]);
    EXPECT_EQ(a.t_near, d[1]);
    EXPECT_EQ(a.patch_radius, d[4]);
    EXPECT_EQ(a.heat_capacity, d[5]);
    EXPECT_EQ(a.inverse_area, d[8]);
    EXPECT_EQ(a.cell_depth, d[9]);
    const ibd::ContactGeometry g = back.geometry(0.01);
    EXPECT_EQ(g.area, d[6]);
    EXPECT_EQ(g.age, d[7]);
    EXPECT_EQ(g.dt, 0.01);
}

TEST(ContactSlots, PackedCountThenSlotsAndLookupByPartner) {
    lig::ContactSlots slots;
    const long wall = lig::wall_key({2, 0, -1});
    slots.set(0, sample_slot(wall));
    slots.set(1, sample_slot(42));
    std::vector<double> buf(lig::ContactSlots::kColumns, -1.0);
    slots.pack(buf.data());
    EXPECT_EQ(buf[0], 2);
    EXPECT_EQ(buf[1], static_cast<double>(wall));
    EXPECT_EQ(buf[1 + lig::ContactSlot::kDoubles], 42);
    for (std::size_t k = 1 + 2 * lig::ContactSlot::kDoubles; k < buf.size(); ++k) EXPECT_EQ(buf[k], 0.0) << k;
    lig::ContactSlots ghost;
    ghost.unpack(buf.data());
    ASSERT_EQ(ghost.size(), 2);
    ASSERT_NE(ghost.find(lig::Partner::atom(42)), nullptr);
    EXPECT_EQ(ghost.find(lig::Partner::atom(42))->patch_T, 312.5);
    EXPECT_TRUE(ghost.find(lig::Partner::atom(42))->partner.kind() == lig::Partner::Kind::Atom);
    EXPECT_TRUE(ghost[0].partner.is_wall());
    EXPECT_EQ(ghost.find(lig::Partner::atom(7)), nullptr);
    ghost.clear();
    EXPECT_EQ(ghost.find(lig::Partner::atom(42)), nullptr);
}

// Walls are a partner kind; their packed key is the one restart files hold, -(w + 1) for the
// primitive of wall w, so old files read unchanged.
TEST(Partner, WallKindAndItsKey) {
    const lig::Partner wall = lig::Partner::wall({3, 0, -1});
    EXPECT_EQ(wall.kind(), lig::Partner::Kind::Wall);
    EXPECT_EQ(wall.key(), -4);
    EXPECT_FALSE(wall.is_triangle());
    EXPECT_EQ(wall.surface().wall, 3);
    const lig::Partner tri = lig::Partner::wall({1, 2, 77});
    EXPECT_TRUE(tri.is_triangle());
    EXPECT_EQ(tri.surface().mesh, 2);
    EXPECT_EQ(tri.surface().triangle, 77);
    EXPECT_EQ(lig::Partner::from_key(tri.key()), tri);
    const lig::Partner atom = lig::Partner::atom(5);
    EXPECT_EQ(atom.kind(), lig::Partner::Kind::Atom);
    EXPECT_EQ(atom.tag(), 5);
    EXPECT_TRUE(wall < atom && tri < atom);  // walls first in a particle's sorted contacts
    const lig::ContactSlot own = sample_slot(wall.key());
    const ibd::ContactSide w = lig::wall_side(20.0, 400.0, own);
    EXPECT_EQ(w.k, 20.0);
    EXPECT_EQ(w.t_near, 400.0);
    EXPECT_EQ(w.alpha, own.alpha);
    EXPECT_EQ(w.patch_radius, own.patch_radius);
    EXPECT_EQ(w.heat_capacity, 1e100);
    EXPECT_EQ(w.inverse_area, 0.0);
}

TEST(ContactBlock, RoundTripOfPartnersAndHistories) {
    static_assert(lig::kContactBlock == lig::record::contact_block(lig::kMaxContacts));
    std::vector<lig::Contact> contacts(3);
    contacts[0].partner = lig::Partner::wall({0, 1, 9});
    contacts[1].partner = lig::Partner::wall({1, 0, -1});
    contacts[2].partner = lig::Partner::atom(12);
    for (int c = 0; c < 3; ++c) contacts[c].history.update(0.1 * c, 1e-8 * (c + 1));
    std::vector<double> block(lig::kContactBlock, -1.0);
    lig::pack_contacts(contacts, block.data());
    EXPECT_EQ(block[0], 3);
    EXPECT_EQ(block[1], static_cast<double>(contacts[0].partner.key()));
    EXPECT_EQ(block[1 + 2 * lig::kContactRecord], 12);
    const std::vector<lig::Contact> back = lig::unpack_contacts(block.data());
    ASSERT_EQ(back.size(), 3u);
    for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(back[c].partner, contacts[c].partner);
        EXPECT_EQ(back[c].history.area(), contacts[c].history.area());
        EXPECT_EQ(back[c].history.effective_age(1.0), contacts[c].history.effective_age(1.0));
    }
}

// Triangles of one mesh touched at one point are one contact under the lowest triangle id.
TEST(MeshHits, SharedPointIsOneContactDistinctPointsStay) {
    std::vector<lig::MeshHit> hits;
    auto hit = [](int tri_id, double x) {
        lig::MeshHit h;
        h.surface = lig::Partner::wall({0, 0, tri_id});
        h.to_wall = {x, 0, -1e-3};
        return h;
    };
    lig::add_mesh_hit(hits, hit(8, 0), 1e-3);
    lig::add_mesh_hit(hits, hit(3, 0), 1e-3);
    lig::add_mesh_hit(hits, hit(5, 0), 1e-3);
    ASSERT_EQ(hits.size(), 1u);
    EXPECT_EQ(hits[0].surface.surface().triangle, 3);
    lig::add_mesh_hit(hits, hit(9, 5e-4), 1e-3);
    EXPECT_EQ(hits.size(), 2u);
}

// Constant omega: q(t) = exp(omega t / 2) q0, i.e. a rotation by |omega| t about omega's axis.
TEST(Orientation, SphereIntegrationMatchesTheClosedFormRotation) {
    const double w[3] = {0.3, -1.1, 2.0};
    const double rate = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    const ibd::Quaternion q0 = lig::random_quaternion(7, 3);
    ibd::Quaternion q = q0;
    const double dt = 1e-3;
    const int steps = 2500;
    for (int s = 0; s < steps; ++s) lig::rotate_by(q, w, dt);
    const double t = steps * dt, half = 0.5 * rate * t, sn = std::sin(half) / rate;
    const ibd::Quaternion r = {std::cos(half), sn * w[0], sn * w[1], sn * w[2]};
    const ibd::Quaternion exact = {r[0] * q0[0] - r[1] * q0[1] - r[2] * q0[2] - r[3] * q0[3],
                                   r[0] * q0[1] + r[1] * q0[0] + r[2] * q0[3] - r[3] * q0[2],
                                   r[0] * q0[2] - r[1] * q0[3] + r[2] * q0[0] + r[3] * q0[1],
                                   r[0] * q0[3] + r[1] * q0[2] - r[2] * q0[1] + r[3] * q0[0]};
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(q[k], exact[k], 1e-12) << k;
    // A body vector along the axis stays; one across it turns by the angle rate * t.
    const ibd::Vec3 axis = {w[0] / rate, w[1] / rate, w[2] / rate};
    const ibd::Vec3 body_axis = ibd::rotate_inverse(q0, axis);
    const ibd::Vec3 still = ibd::rotate(q, body_axis);
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(still[d], axis[d], 1e-12);
    const ibd::Vec3 across = {w[1] / rate, -w[0] / rate, 0};  // normal to the axis
    const double norm = std::sqrt(across[0] * across[0] + across[1] * across[1]);
    const ibd::Vec3 u = {across[0] / norm, across[1] / norm, 0};
    const ibd::Vec3 turned = ibd::rotate(q, ibd::rotate_inverse(q0, u));
    EXPECT_NEAR(turned[0] * u[0] + turned[1] * u[1] + turned[2] * u[2], std::cos(rate * t), 1e-12);
    const double zero[3] = {0, 0, 0};
    ibd::Quaternion p = q0;
    lig::rotate_by(p, zero, dt);
    EXPECT_EQ(p, q0);
}

TEST(Orientation, RandomIsUnitAndPerAtom) {
    const ibd::Quaternion a = lig::random_quaternion(11, 1), b = lig::random_quaternion(11, 2);
    EXPECT_EQ(a, lig::random_quaternion(11, 1));
    EXPECT_NE(a, b);
    double mean_z[3] = {0, 0, 0};
    const int n = 4000;
    for (long tag = 1; tag <= n; ++tag) {
        const ibd::Quaternion q = lig::random_quaternion(5, tag);
        EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-14);
        const ibd::Vec3 z = ibd::rotate(q, {0, 0, 1});
        for (int d = 0; d < 3; ++d) mean_z[d] += z[d] / n;
    }
    for (int d = 0; d < 3; ++d) EXPECT_LT(std::fabs(mean_z[d]), 0.05) << d;  // uniform: mean 0, sd 1/sqrt(3n)
}

// The global vector from one reduction equals the sums the fix made entry by entry before.
TEST(LedgerTotals, EqualTheOldSums) {
    const int n = 4;
    std::vector<std::unique_ptr<ibd::ParticleSolver>> solvers;
    for (int p = 0; p < 3; ++p) {
        solvers.push_back(ibd::make_solver({1e-3, 1e-3, 1e-3, 2}, n, ibd::Material{1, 1000, 800}, ibd::Boundary::adiabatic(n)));
        solvers.back()->fill(300 + 10 * p);
    }
    lig::Tally pending;
    pending.add(*solvers[2], +1);  // left this rank
    lig::Tally removed{1.5, 2.5, -0.25};
    lig::PlanCounts plans;
    plans.add(ibd::StepPlan::Resolved), plans.add(ibd::StepPlan::Lumped), plans.add(ibd::StepPlan::Lumped);
    plans.add(ibd::StepPlan::Skip);
    const std::array<double, lig::kBooked> booked = {0.5, 0.125, -0.0625};
    const std::vector<double> walls = {3.0, -1.0};

    lig::LedgerTerms terms(static_cast<int>(walls.size()));
    for (int p = 0; p < 2; ++p) terms.add_particle(*solvers[p]);
    terms.add_pending(pending);
    terms.set_plans(plans);
    terms.set_booked(booked);
    terms.set_walls(walls);
    const std::vector<double> v = lig::global_vector(terms.data(), removed);  // one rank: the sum is the terms

    // The old arithmetic of compute_vector (one rank).
    double stored = 0, initial = 0, heat_in = 0, bytes = 0;
    for (int p = 0; p < 2; ++p) {
        stored += solvers[p]->energy();
        initial += solvers[p]->ledger().initial_J;
        heat_in += solvers[p]->ledger().heat_in();
        bytes += static_cast<double>(solvers[p]->bytes());
    }
    initial += pending.initial;
    heat_in += pending.boundary;
    const double inserted = initial + removed.initial, reset = booked[lig::kSetJ];
    const double boundary = heat_in + removed.boundary, gone = pending.energy + removed.energy;
    const double imbalance = stored - inserted - boundary - reset + gone;
    const double scale = std::max({std::fabs(stored), std::fabs(inserted), std::fabs(boundary), std::fabs(reset),
                                   std::fabs(gone), 1e-300});
    const std::vector<double> old = {stored, boundary, gone, imbalance, inserted, imbalance / scale, 1, 1, 2,
                                     bytes / 2, booked[0], booked[1], booked[2], walls[0], walls[1]};
    ASSERT_EQ(v.size(), old.size());
    for (std::size_t k = 0; k < v.size(); ++k) EXPECT_EQ(v[k], old[k]) << "f_ID[" << k + 1 << "]";
    EXPECT_EQ(static_cast<int>(v.size()), lig::kVectorEntries + lig::kBooked + 2);
}

TEST(LedgerTotals, CacheHoldsForOneStepUntilInvalidated) {
    lig::LedgerCache cache;
    EXPECT_FALSE(cache.fresh(0));
    cache.keep(10, {1.0, 2.0});
    EXPECT_TRUE(cache.fresh(10));
    EXPECT_FALSE(cache.fresh(11));
    EXPECT_EQ(cache.values()[1], 2.0);
    cache.invalidate();
    EXPECT_FALSE(cache.fresh(10));
}

TEST(PlanCounts, OrderOfStepPlan) {
    lig::PlanCounts p;
    p.add(ibd::StepPlan::Skip);
    EXPECT_EQ(p[static_cast<int>(ibd::StepPlan::Skip)], 1);
    EXPECT_EQ(p[1], 1);  // f_ID[8]: skipped
    ++p[static_cast<int>(ibd::StepPlan::Resolved)];
    EXPECT_EQ(p[ibd::StepPlan::Resolved], 1);
    p.clear();
    EXPECT_EQ(p[ibd::StepPlan::Skip], 0);
}

// The global restart record keeps its layout (count, removed energy / initial / boundary,
// f_ID[11..13], walls), so restart files written before still read.
TEST(LedgerRecord, OldLayoutRoundTripAndRefusals) {
    const lig::Tally removed{1.25, -2.5, 0.75};
    const std::vector<double> booked = {0.5, 0.25, 0.125, 7.0, 8.0};  // three booked, two walls
    const std::vector<double> list = lig::ledger_record(removed, booked);
    const std::vector<double> old = {9, 1.25, -2.5, 0.75, 0.5, 0.25, 0.125, 7.0, 8.0};
    EXPECT_EQ(list, old);
    lig::Tally back;
    std::vector<double> booked_back;
    const char* buf = reinterpret_cast<const char*>(list.data());
    EXPECT_EQ(lig::read_ledger_record(buf, 2, back, booked_back), "");
    EXPECT_EQ(back.energy, removed.energy);
    EXPECT_EQ(back.initial, removed.initial);
    EXPECT_EQ(back.boundary, removed.boundary);
    EXPECT_EQ(booked_back, booked);
    const std::string walls = lig::read_ledger_record(buf, 3, back, booked_back);
    EXPECT_NE(walls.find("this deck needs 10"), std::string::npos) << walls;
    std::vector<double> damaged = list;
    damaged[5] = std::nan("");
    EXPECT_NE(lig::read_ledger_record(reinterpret_cast<const char*>(damaged.data()), 2, back, booked_back).find("not finite"),
              std::string::npos);
}

namespace {

double total_watts(const std::vector<ibd::PointSource>& sources) {
    double w = 0;
    for (const ibd::PointSource& s : sources) w += s.watts;
    return w;
}

// Two spheres (tags 1 and 2, indices 0 and 1) touching on the x axis; index 2 is a ghost copy of
// atom 2, its slots received as packed doubles.
struct PairScene {
    static constexpr double r = 1e-3, area = 2e-8, dt = 1e-3;
    std::unique_ptr<ibd::ContactModel> model = ibd::make_contact_model("slab_pointsource");
    std::unique_ptr<ibd::ParticleSolver> body1, body2;
    lig::ContactExchange exchange;
    PairScene() {
        const ibd::Material m{2.0, 2500, 800};
        body1 = ibd::make_solver({r, r, r, 2}, 6, m, ibd::Boundary::adiabatic(6));
        body2 = ibd::make_solver({r, r, r, 2}, 6, m, ibd::Boundary::adiabatic(6));
        body1->fill(300);
        body2->fill(400);
        exchange.configure({model.get(), 0.05, false});
        exchange.resize(3);
    }
    void update(int i, const ibd::ParticleSolver& body, lig::Partner partner, int j, double side) {
        const auto geometry = [side](lig::Partner, int, lig::Offset& o) {
            o = {side * (r - 1e-5), 0, 0};
            return area;
        };
        const auto inherit = [](const std::vector<lig::Contact>&, lig::Contact&) {};
        exchange.update(i, {{partner, j}}, 0.0, dt, body, {1, 0, 0, 0}, geometry, inherit);
        exchange.read_patch_temperatures(i, body);
    }
};

const lig::ContactExchange::WallSide no_wall = [](lig::Partner, const lig::ContactSlot& own) {
    return lig::wall_side(1, 1, own);
};

}  // namespace

// The heat into one side is the heat out of the other, and the same to the bit with the partner
// local or a ghost whose slots came through the forward-communication layout.
TEST(ContactExchange, PairIsConservativeBitwiseLocalOrGhost) {
    PairScene p;
    p.update(0, *p.body1, lig::Partner::atom(2), 1, +1);
    p.update(1, *p.body2, lig::Partner::atom(1), 0, -1);
    std::vector<double> walls;
    lig::ContactBound bound;
    std::vector<ibd::PointSource> s1, s2;
    p.exchange.evaluate(0, 1, p.dt, no_wall, walls, bound, s1);
    p.exchange.evaluate(1, 2, p.dt, no_wall, walls, bound, s2);
    const double q1 = total_watts(s1), q2 = total_watts(s2);
    EXPECT_GT(q1, 0);  // 300 K takes heat from 400 K
    // Both owners evaluated the model on the same slots in the same order (one q1); spread over
    // each side's own patch cells, the totals agree to round-off of the spreading.
    EXPECT_NEAR(q1, -q2, 1e-12 * std::fabs(q1));
    EXPECT_EQ(bound.evaluations, 2);
    ASSERT_EQ(p.exchange.contacts(0).size(), 1u);
    EXPECT_EQ(p.exchange.contacts(0)[0].partner, lig::Partner::atom(2));
    EXPECT_EQ(p.exchange.slots(0)[0].area, PairScene::area);
    EXPECT_EQ(p.exchange.slots(0)[0].k, 2.0);

    std::vector<double> buf(lig::ContactSlots::kColumns);
    p.exchange.slots(1).pack(buf.data());
    p.exchange.slots(2).unpack(buf.data());
    p.update(0, *p.body1, lig::Partner::atom(2), 2, +1);  // the partner is now the ghost
    std::vector<ibd::PointSource> g1;
    p.exchange.evaluate(0, 1, p.dt, no_wall, walls, bound, g1);
    EXPECT_EQ(total_watts(g1), q1);
}

// A contact counts only when each side lists the other; a wall is evaluated against its side and
// its heat booked on the wall.
TEST(ContactExchange, OneSidedPairIsLeftOutWallHeatIsBooked) {
    PairScene p;
    p.update(0, *p.body1, lig::Partner::atom(2), 1, +1);
    p.exchange.slots(1).clear();  // atom 2 does not list atom 1
    std::vector<double> walls(3, 0.0);
    lig::ContactBound bound;
    std::vector<ibd::PointSource> s;
    p.exchange.evaluate(0, 1, p.dt, no_wall, walls, bound, s);
    EXPECT_TRUE(s.empty());
    EXPECT_EQ(bound.evaluations, 0);

    p.update(0, *p.body1, lig::Partner::wall({2, 0, -1}), -1, -1);
    const lig::ContactExchange::WallSide hot = [](lig::Partner w, const lig::ContactSlot& own) {
        EXPECT_EQ(w.surface().wall, 2);
        return lig::wall_side(20.0, 500.0, own);
    };
    p.exchange.evaluate(0, 1, p.dt, hot, walls, bound, s);
    const double q = total_watts(s);
    EXPECT_GT(q, 0);
    EXPECT_NEAR(walls[2], q * p.dt, 1e-12 * q * p.dt);
    EXPECT_EQ(walls[0], 0.0);
}
