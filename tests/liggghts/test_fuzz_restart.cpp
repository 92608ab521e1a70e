// The per-atom record of fix ibd/superquadric (liggghts/restart_record.hpp) against damaged and
// mismatched input: every corruption ends in an error string, never a crash or an out-of-bounds
// read (each record is checked from a buffer of exactly the readable size, so that the
// sanitize build sees any overrun), and a record that passes unpacks into a working solver.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "ibd/contact.hpp"
#include "splitmix.hpp"
#include "ibd/solver.hpp"
#include "liggghts/restart_record.hpp"

namespace rec = ibd::lig::record;

namespace {

constexpr int kMaxContacts = 16;  // FixIbdSuperquadric::kMaxContacts

using Rng = ibd::test::SplitMix;

rec::Definition definition(int grid, ibd::Precision p, const std::string& model) {
    rec::Definition d;
    d.grid = grid;
    d.precision = p;
    d.contact_model = model;
    d.max_contacts = kMaxContacts;
    d.has_shape = true;
    d.shape = {1e-3, 8e-4, 7e-4, 3, 2};
    return d;
}

std::unique_ptr<ibd::ParticleSolver> solver_for(const rec::Definition& d) {
    static ibd::MetricCache metrics;  // this test's
    return ibd::make_solver(metrics, d.shape, d.grid, {5, 2500, 1000}, ibd::Boundary::adiabatic(d.grid), d.precision);
}

// A record as the fix writes it: a non-uniform field, a ledger, `contacts` open contacts.
std::vector<double> make_record(const rec::Definition& d, bool with_body, int contacts, Rng& rng) {
    std::vector<double> buf(rec::length(d, with_body), 0.0);
    rec::write_header(buf.data(), d, with_body, {0.5, 0.5, -0.5, 0.5});
    if (with_body) {
        auto s = solver_for(d);
        s->set_field([&](const ibd::Vec3&) { return 300 + 100 * rng.uniform(); });
        s->pack(buf.data() + rec::kHeader);
        if (d.contact_model != "none") {
            double* b = buf.data() + rec::kHeader + s->state_size();
            b[0] = contacts;
            for (int c = 0; c < contacts; ++c) {
                ibd::ContactHistory h;
                for (int k = 0; k <= c; ++k) h.update(1e-4 * k, 1e-8 * (k + 1));
                b[1 + c * rec::kContactRecord] = c % 3 == 2 ? -(c + 1) : 10 + c;  // atoms and walls
                h.pack(b + 2 + c * rec::kContactRecord);
            }
        }
    }
    rec::seal(buf.data(), static_cast<int>(buf.size()));
    return buf;
}

// What the fix does with a record check() passed: unpack field, ledger and contact histories.
void read_like_the_fix(const std::vector<double>& buf, const rec::Definition& d) {
    if (!rec::has_body(buf.data())) return;
    auto s = solver_for(d);
    s->unpack(rec::body(buf.data()));
    ASSERT_TRUE(std::isfinite(s->energy()));
    if (d.contact_model == "none") return;
    const double* b = rec::contacts(buf.data(), s->state_size());
    for (int c = 0; c < static_cast<int>(b[0]); ++c) {
        ibd::ContactHistory h;
        h.unpack(b + 2 + c * rec::kContactRecord);
        EXPECT_TRUE(std::isfinite(h.area()));
    }
}

// check() reading from a heap block of exactly `room` doubles.
std::string check_exact(const std::vector<double>& buf, long room, const rec::Definition& d) {
    std::vector<double> exact(buf.begin(), buf.begin() + room);
    return rec::check(exact.data(), room, d);
}

struct Case {
    rec::Definition d;
    bool body;
    int contacts;
};

std::vector<Case> cases() {
    std::vector<Case> out;
    for (int grid : {4, 6})
        for (ibd::Precision p : {ibd::Precision::Double, ibd::Precision::Float})
            for (const char* model : {"none", "slab_pointsource", "liggghts"})
                out.push_back({definition(grid, p, model), true, std::string(model) == "none" ? 0 : 5});
    out.push_back({definition(4, ibd::Precision::Double, "none"), false, 0});
    out.push_back({definition(4, ibd::Precision::Double, "slab_pointsource"), false, 0});
    out.push_back({definition(4, ibd::Precision::Double, "slab_pointsource"), true, kMaxContacts});
    return out;
}

std::uint64_t bits(double v) {
    std::uint64_t u;
    std::memcpy(&u, &v, sizeof u);
    return u;
}

double from_bits(std::uint64_t u) {
    double v;
    std::memcpy(&v, &u, sizeof v);
    return v;
}

}  // namespace

TEST(RestartRecord, WrittenRecordsPassAndUnpackBitwise) {
    Rng rng{1};
    for (const Case& c : cases()) {
        const std::vector<double> buf = make_record(c.d, c.body, c.contacts, rng);
        EXPECT_EQ(rec::check(buf.data(), static_cast<long>(buf.size()), c.d), "");
        // More room than the record (restart: the space of the fixes after this one) is fine.
        std::vector<double> roomy = buf;
        roomy.resize(buf.size() + 40, 7.0);
        EXPECT_EQ(rec::check(roomy.data(), static_cast<long>(roomy.size()), c.d), "");
        read_like_the_fix(buf, c.d);
        if (!c.body) continue;
        auto s = solver_for(c.d);
        s->unpack(rec::body(buf.data()));
        std::vector<double> again(s->state_size());
        s->pack(again.data());
        EXPECT_EQ(0, std::memcmp(again.data(), rec::body(buf.data()), again.size() * sizeof(double)));
    }
}

TEST(RestartRecord, ChangedDefinitionIsNamed) {
    Rng rng{2};
    const rec::Definition d = definition(6, ibd::Precision::Double, "slab_pointsource");
    const std::vector<double> buf = make_record(d, true, 3, rng);
    const long n = static_cast<long>(buf.size());
    rec::Definition other = d;
    other.grid = 8;
    EXPECT_EQ(rec::check(buf.data(), n, other),
              "does not match grid 8 (written with grid 6; re-specify the fix with the grid it was written with)");
    other = d;
    other.precision = ibd::Precision::Float;
    EXPECT_EQ(rec::check(buf.data(), n, other), "does not match precision float (written with precision double)");
    other = d;
    other.contact_model = "none";
    EXPECT_EQ(rec::check(buf.data(), n, other),
              "does not match contact_model none (written with contact_model slab_pointsource)");
    other.contact_model = "liggghts";
    EXPECT_EQ(rec::check(buf.data(), n, other),
              "does not match contact_model liggghts (written with contact_model slab_pointsource)");
    other = d;
    other.shape.b = 9e-4;
    EXPECT_EQ(rec::check(buf.data(), n, other),
              "does not match this atom's shape a b c n1 n2 = 0.001 0.0009 0.0007 3 2 (written with "
              "0.001 0.0008 0.0007 3 2; re-specify the fix's shape as it was written)");
    other = d;
    other.shape.n2 = 3;  // n2 = n1: the one-exponent shape
    EXPECT_NE(rec::check(buf.data(), n, other).find("does not match this atom's shape"), std::string::npos);
    other = d;
    other.has_shape = false;
    EXPECT_NE(rec::check(buf.data(), n, other).find("but the fix gives this atom no shape now"), std::string::npos);
    // n2 = 0 and n2 = n1 name the same one-exponent shape.
    rec::Definition one = definition(4, ibd::Precision::Double, "none");
    one.shape.n2 = 0;
    const std::vector<double> b1 = make_record(one, true, 0, rng);
    one.shape.n2 = one.shape.m;
    EXPECT_EQ(rec::check(b1.data(), static_cast<long>(b1.size()), one), "");
    // A record without a body carries no definition to match.
    const std::vector<double> bare = make_record(d, false, 0, rng);
    EXPECT_EQ(rec::check(bare.data(), rec::kHeader, definition(8, ibd::Precision::Float, "none")), "");
}

// Every bit of every entry: the checksum (or a bound before it) catches each single flip.
TEST(RestartRecord, EverySingleBitFlipFails) {
    Rng rng{3};
    long flips = 0;
    for (const Case& c : cases()) {
        if (c.d.grid != 4) continue;
        const std::vector<double> buf = make_record(c.d, c.body, c.contacts, rng);
        const long n = static_cast<long>(buf.size());
        for (long k = 0; k < n; ++k)
            for (int bit = 0; bit < 64; ++bit, ++flips) {
                std::vector<double> bad = buf;
                bad[k] = from_bits(bits(bad[k]) ^ (std::uint64_t(1) << bit));
                ASSERT_NE(rec::check(bad.data(), n, c.d), "") << "entry " << k << " bit " << bit;
            }
    }
    EXPECT_GT(flips, 100000);
}

TEST(RestartRecord, TruncationsFail) {
    Rng rng{4};
    for (const Case& c : cases()) {
        const std::vector<double> buf = make_record(c.d, c.body, c.contacts, rng);
        const long n = static_cast<long>(buf.size());
        for (long room = 0; room < n; ++room) ASSERT_NE(check_exact(buf, room, c.d), "") << "room " << room;
        // The length entry shortened (a truncated field), resealed or not: fails either way.
        for (long len = rec::kHeader; len < n; len += 7) {
            std::vector<double> cut = buf;
            cut[0] = static_cast<double>(len);
            ASSERT_NE(check_exact(cut, n, c.d), "");
            rec::seal(cut.data(), static_cast<int>(len));
            ASSERT_NE(check_exact(cut, n, c.d), "");
        }
    }
}

// Damage that leaves the length entry as its header implies can wait for the collective error;
// damage to the length, the body flag, the grid or the model cannot (the next fix's data would
// be looked for in the wrong place).
TEST(RestartRecord, LengthConsistency) {
    Rng rng{6};
    for (const Case& c : cases()) {
        std::vector<double> buf = make_record(c.d, c.body, c.contacts, rng);
        const long n = static_cast<long>(buf.size());
        EXPECT_TRUE(rec::length_consistent(buf.data(), n, kMaxContacts));
        EXPECT_FALSE(rec::length_consistent(buf.data(), n - 1, kMaxContacts));
        for (int k : {0, 2, 3}) {
            if (k == 3 && !c.body) continue;  // a bare record has no grid to imply a length
            std::vector<double> bad = buf;
            bad[k] = k == 2 ? 1 - bad[2] : bad[k] + 1;
            EXPECT_FALSE(rec::length_consistent(bad.data(), n + 100, kMaxContacts)) << k;
        }
        if (c.body && c.d.contact_model != "none") {
            std::vector<double> bad = buf;
            bad[5] = 0;  // the contact model cleared: no block implied
            EXPECT_FALSE(rec::length_consistent(bad.data(), n, kMaxContacts));
        }
        if (c.body) {
            std::vector<double> bad = buf;
            bad[rec::kHeader + 3] = std::numeric_limits<double>::quiet_NaN();  // field: length still right
            EXPECT_TRUE(rec::length_consistent(bad.data(), n, kMaxContacts));
        }
    }
}

// The values the issue found: 1e7 contacts (was a segfault), a cleared body flag (was a silent
// reset to T0), NaN in the ledger (was `nan` imbalance), huge lengths. Resealed as well, as if
// the writer were wrong: the value checks behind the checksum must catch them too.
TEST(RestartRecord, HugeCountsAndBadValuesFail) {
    Rng rng{5};
    const rec::Definition d = definition(4, ibd::Precision::Double, "slab_pointsource");
    const std::vector<double> buf = make_record(d, true, 4, rng);
    const long n = static_cast<long>(buf.size());
    const long block = rec::kHeader + 64 + static_cast<long>(ibd::ParticleSolver::kLedgerDoubles);
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    struct Edit {
        long at;
        double value;
        const char* resealed_message;  // what the value check says once the checksum is right
    };
    const Edit edits[] = {
        {block, 1e7, "holds 1e+07 contacts"},
        {block, -1, "holds -1 contacts"},
        {block, nan, "holds nan contacts"},
        {block, 2.5, "holds 2.5 contacts"},
        {block + 2, 1e7, "area history entries"},          // ContactHistory's count of annuli
        {block + 2, 17, "area history entries"},
        {block + 1, 0, "partner key 0"},
        {block + 1, 1e300, "partner key"},
        {block + 3, inf, "non-finite area history"},
        {rec::kHeader + 64 + 1, nan, "non-finite energy ledger entry"},
        {rec::kHeader + 5, nan, "holds temperature nan in cell 5"},
        {rec::kHeader + 9, -inf, "holds temperature -inf in cell 9"},
        {2, 0, "has length"},     // body flag cleared: the record is longer than a bare one
        {2, 0.5, "has body flag 0.5"},
        {11, 0, nullptr},         // one zero quaternion entry is still an orientation
        {3, 1e7, "does not match grid 4 (written with grid 1e+07"},
    };
    for (const Edit& e : edits) {
        std::vector<double> bad = buf;
        bad[e.at] = e.value;
        EXPECT_EQ(rec::check(bad.data(), n, d), "fails its checksum (damaged restart file)") << e.at;
        rec::seal(bad.data(), static_cast<int>(n));
        const std::string why = rec::check(bad.data(), n, d);
        if (e.resealed_message) EXPECT_NE(why.find(e.resealed_message), std::string::npos) << why;
        else EXPECT_EQ(why, "");
    }
    for (double len : {1e7, 1e300, -1.0, nan, inf, 2147483648.0, 84.5, 16.0}) {
        std::vector<double> bad = buf;
        bad[0] = len;
        EXPECT_NE(rec::check(bad.data(), n, d).find("has length"), std::string::npos) << len;
    }
    std::vector<double> zero_q = buf;
    for (int k = 11; k < 15; ++k) zero_q[k] = 0;
    rec::seal(zero_q.data(), static_cast<int>(n));
    EXPECT_NE(rec::check(zero_q.data(), n, d).find("orientation of zero"), std::string::npos);
    std::vector<double> float_range = make_record(definition(4, ibd::Precision::Float, "none"), true, 0, rng);
    float_range[rec::kHeader] = 1e39;  // beyond a float: the cast would be undefined
    rec::seal(float_range.data(), static_cast<int>(float_range.size()));
    EXPECT_NE(rec::check(float_range.data(), static_cast<long>(float_range.size()),
                         definition(4, ibd::Precision::Float, "none")).find("holds temperature 1e+39"),
              std::string::npos);
}

// Deterministic fuzz, 4000 damaged records: truncations, bursts of bit flips, entries replaced
// by values at the limits, huge lengths and counts. Unsealed damage must fail; resealed damage
// (a writer bug) may pass only as a record that unpacks into a finite, working solver.
TEST(RestartRecord, FuzzedRecordsEndInErrorOrAWorkingSolver) {
    Rng rng{20240601};
    const double special[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                              -std::numeric_limits<double>::infinity(), 1e7, -1e7, 1e300, -0.0, 0.0, 1.0, -1.0,
                              2147483647.0, 4294967296.0, 9007199254740993.0, 5e-324, 17.0, 16.0, 0.5,
                              rec::kFormat};
    const std::vector<Case> all = cases();
    long failed = 0, passed_resealed = 0, total = 0;
    for (int trial = 0; trial < 4000; ++trial, ++total) {
        const Case& c = all[rng.below(static_cast<long>(all.size()))];
        std::vector<double> buf = make_record(c.d, c.body, c.contacts, rng);
        const std::vector<double> original = buf;
        long room = static_cast<long>(buf.size());
        const int kind = static_cast<int>(rng.below(4));
        if (kind == 0) {  // truncated: less room than the record
            room = rng.below(room);
        } else if (kind == 1) {  // 1..8 bit flips anywhere
            for (long f = 1 + rng.below(8); f > 0; --f) {
                const long k = rng.below(room);
                buf[k] = from_bits(bits(buf[k]) ^ (std::uint64_t(1) << rng.below(64)));
            }
        } else if (kind == 2) {  // 1..3 entries replaced by a value at the limits
            for (long f = 1 + rng.below(3); f > 0; --f) {
                const long k = rng.below(room);
                const double v = special[rng.below(sizeof special / sizeof special[0])];
                buf[k] = bits(v) == bits(buf[k]) ? from_bits(bits(v) ^ 1) : v;
            }
        } else {  // a huge or negative length / contact count
            const long k = rng.below(2) == 0 || !c.body || c.d.contact_model == "none"
                               ? 0 : rec::kHeader + c.d.grid * c.d.grid * c.d.grid + ibd::ParticleSolver::kLedgerDoubles;
            buf[k] = special[3 + rng.below(6)];
        }
        // Two flips of one bit, or a value put back, leave the record as it was.
        const bool unchanged = room == static_cast<long>(buf.size()) &&
                               std::memcmp(buf.data(), original.data(), buf.size() * sizeof(double)) == 0;
        const bool reseal = kind != 0 && rng.below(3) == 0;
        if (reseal && room >= rec::kHeader) rec::seal(buf.data(), static_cast<int>(room));
        const std::string why = check_exact(buf, room, c.d);
        if (!why.empty()) {
            ++failed;
            continue;
        }
        ASSERT_TRUE(reseal || unchanged) << "trial " << trial << ": damaged record passed unsealed";
        ++passed_resealed;
        read_like_the_fix(std::vector<double>(buf.begin(), buf.begin() + room), c.d);
    }
    EXPECT_EQ(total, 4000);
    EXPECT_GT(failed, 3000);
    std::printf("fuzzed records: %ld, failed with an error: %ld, resealed and still valid: %ld\n", total, failed,
                passed_resealed);
}
