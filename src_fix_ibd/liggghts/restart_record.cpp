#include "liggghts/restart_record.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace ibd::lig::record {

namespace {

constexpr int kFlag = 2, kGrid = 3, kPrecision = 4, kModel = 5, kShape = 6, kQuat = 11, kSum = 15;
constexpr double kMaxKey = 9007199254740992.0;  // 2^53: contact keys travel exactly below it

// v as a whole number in [lo, hi] (false for NaN, infinities and fractions).
bool whole(double v, double lo, double hi, long& out) {
    if (!(v >= lo && v <= hi) || v != std::floor(v)) return false;
    out = static_cast<long>(v);
    return true;
}

// The shortest text that reads back as v.
std::string num(double v) {
    for (int digits = 6; digits <= 17; ++digits) {
        std::ostringstream s;
        s.precision(digits);
        s << v;
        if (std::strtod(s.str().c_str(), nullptr) == v || !std::isfinite(v)) return s.str();
    }
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
}

const char* precision_name(double id) { return id == 0 ? "double" : id == 1 ? "float" : "unknown"; }

std::string model_name(double id) {
    if (id == 0) return "none";
    for (const ContactModelEntry& e : contact_model_table())
        if (static_cast<double>(model_id(e.name)) == id) return e.name;
    return "an unknown model (id " + num(id) + ")";
}

std::array<double, 5> shape_entries(const Shape& s) { return {s.a, s.b, s.c, s.m, s.xy_exponent()}; }

std::string shape_text(const double* v) {
    return num(v[0]) + " " + num(v[1]) + " " + num(v[2]) + " " + num(v[3]) + " " + num(v[4]);
}

bool stored_sum(const double* buf, std::uint64_t& out) {
    long hi = 0, lo = 0;
    if (!whole(buf[kSum], 0, 4294967295.0, hi) || !whole(buf[kSum + 1], 0, 4294967295.0, lo)) return false;
    out = static_cast<std::uint64_t>(hi) << 32 | static_cast<std::uint64_t>(lo);
    return true;
}

// The fix's definition against the one the record was written with (a record with a body).
std::string definition_change(const double* buf, const Definition& now) {
    if (buf[kGrid] != now.grid)
        return "does not match grid " + std::to_string(now.grid) + " (written with grid " + num(buf[kGrid]) +
               "; re-specify the fix with the grid it was written with)";
    const double precision = now.precision == Precision::Double ? 0 : 1;
    if (buf[kPrecision] != precision)
        return std::string("does not match precision ") + precision_name(precision) + " (written with precision " +
               precision_name(buf[kPrecision]) + ")";
    if (buf[kModel] != static_cast<double>(model_id(now.contact_model)))
        return "does not match contact_model " + now.contact_model + " (written with contact_model " +
               model_name(buf[kModel]) + ")";
    if (!now.has_shape)
        return "holds a thermal body of shape a b c n1 n2 = " + shape_text(buf + kShape) +
               ", but the fix gives this atom no shape now";
    const std::array<double, 5> shape = shape_entries(now.shape);
    for (int k = 0; k < 5; ++k)
        if (buf[kShape + k] != shape[k])
            return "does not match this atom's shape a b c n1 n2 = " + shape_text(shape.data()) + " (written with " +
                   shape_text(buf + kShape) + "; re-specify the fix's shape as it was written)";
    return "";
}

// Temperatures and ledger: finite, and in the range of a float for precision float.
std::string body_values(const double* body, long cells, Precision precision) {
    const double limit = precision == Precision::Float ? FLT_MAX : DBL_MAX;
    for (long c = 0; c < cells; ++c)
        if (!(std::fabs(body[c]) <= limit))
            return "holds temperature " + num(body[c]) + " in cell " + std::to_string(c) + " (damaged restart file)";
    for (std::size_t k = 0; k < ParticleSolver::kLedgerDoubles; ++k)
        if (!std::isfinite(body[cells + k]))
            return "holds a non-finite energy ledger entry (damaged restart file)";
    return "";
}

std::string contact_values(const double* block, int max_contacts) {
    long count = 0;
    if (!whole(block[0], 0, max_contacts, count))
        return "holds " + num(block[0]) + " contacts, not a count in [0, " + std::to_string(max_contacts) +
               "] (damaged restart file)";
    for (long c = 0; c < count; ++c) {
        const double* r = block + 1 + c * kContactRecord;
        long key = 0, used = 0;
        if (!whole(r[0], -kMaxKey, kMaxKey, key) || key == 0)
            return "contact " + std::to_string(c) + ": partner key " + num(r[0]) + " is neither an atom id nor a wall";
        if (!whole(r[1], 0, ContactHistory::kSlots, used))
            return "contact " + std::to_string(c) + ": " + num(r[1]) + " area history entries, not a count in [0, " +
                   std::to_string(ContactHistory::kSlots) + "] (damaged restart file)";
        for (int k = 2; k < kContactRecord; ++k)
            if (!std::isfinite(r[k]))
                return "contact " + std::to_string(c) + ": non-finite area history (damaged restart file)";
    }
    return "";
}

}  // namespace

std::uint32_t model_id(const std::string& contact_model) {
    if (contact_model == "none") return 0;
    std::uint32_t h = 2166136261u;  // FNV-1a
    for (const unsigned char ch : contact_model) h = (h ^ ch) * 16777619u;
    return h == 0 ? 1 : h;
}

int length(const Definition& d, bool with_body) {
    if (!with_body) return kHeader;
    const long cells = static_cast<long>(d.grid) * d.grid * d.grid;
    return static_cast<int>(kHeader + cells + ParticleSolver::kLedgerDoubles + (d.contact_model == "none" ? 0 : contact_block(d.max_contacts)));
}

void write_header(double* buf, const Definition& d, bool with_body, const std::array<double, 4>& q) {
    buf[1] = kFormat;
    buf[kFlag] = with_body ? 1 : 0;
    buf[kGrid] = d.grid;
    buf[kPrecision] = d.precision == Precision::Double ? 0 : 1;
    buf[kModel] = static_cast<double>(model_id(d.contact_model));
    const std::array<double, 5> shape = with_body ? shape_entries(d.shape) : std::array<double, 5>{};
    std::copy(shape.begin(), shape.end(), buf + kShape);
    std::copy(q.begin(), q.end(), buf + kQuat);
}

// A multiply-rotate hash, one step per double. Each step is a bijection of the state for a fixed
// input word and of the word for a fixed state, so a record that differs from the sealed one in
// any single entry (any bit flip) always fails; other damage passes with probability 2^-64.
std::uint64_t checksum(const double* buf, int n) {
    std::uint64_t h = 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(n);
    for (int k = 0; k < n; ++k) {
        std::uint64_t w = 0;
        if (k != kSum && k != kSum + 1) std::memcpy(&w, buf + k, sizeof w);
        h ^= w * 0x87C37B91114253D5ull;
        h = (h << 31 | h >> 33) * 5 + 0x52DCE729u;
    }
    h ^= h >> 33;  // MurmurHash3's finaliser: every input bit reaches both halves
    h *= 0xFF51AFD7ED558CCDull;
    h ^= h >> 33;
    h *= 0xC4CEB9FE1A85EC53ull;
    return h ^ (h >> 33);
}

int seal(double* buf, int n) {
    buf[0] = n;
    const std::uint64_t h = checksum(buf, n);
    buf[kSum] = static_cast<double>(h >> 32);
    buf[kSum + 1] = static_cast<double>(h & 0xFFFFFFFFu);
    return n;
}

bool length_consistent(const double* buf, long room, int max_contacts) {
    long n = 0, grid = 0;
    if (room < kHeader || !whole(buf[0], kHeader, static_cast<double>(room), n)) return false;
    if (buf[kFlag] == 0) return n == kHeader;
    if (buf[kFlag] != 1 || !whole(buf[kGrid], 1, 2048, grid) || !std::isfinite(buf[kModel])) return false;
    return n == kHeader + grid * grid * grid + static_cast<long>(ParticleSolver::kLedgerDoubles) + (buf[kModel] == 0 ? 0 : contact_block(max_contacts));
}

std::string check(const double* buf, long room, const Definition& now) {
    if (room < kHeader)
        return "is cut short: " + std::to_string(room) + " values stored for the atom, a record has at least " +
               std::to_string(kHeader) + " (damaged restart file)";
    long n = 0;
    if (!whole(buf[0], kHeader, static_cast<double>(room), n))
        return "has length " + num(buf[0]) + ", not a whole number in [" + std::to_string(kHeader) + ", " +
               std::to_string(room) + "] (damaged restart file)";
    if (buf[1] != kFormat)
        return "has format tag " + num(buf[1]) + ", not " + num(kFormat) +
               " (damaged restart file, or written by another version of the fix)";
    std::uint64_t sum = 0;
    if (!stored_sum(buf, sum) || sum != checksum(buf, static_cast<int>(n)))
        return "fails its checksum (damaged restart file)";
    // As the fix wrote it: what follows is whether it fits the fix now, and defence in depth.
    if (buf[kFlag] != 0 && buf[kFlag] != 1) return "has body flag " + num(buf[kFlag]) + " (damaged restart file)";
    double norm = 0;
    for (int k = 0; k < 4; ++k) norm += buf[kQuat + k] * buf[kQuat + k];
    if (!(norm > 0 && std::isfinite(norm))) return "holds an orientation of zero or non-finite length";
    if (!has_body(buf))
        return n == kHeader ? "" : "has length " + std::to_string(n) + " without a thermal body, not " +
                                       std::to_string(kHeader) + " (damaged restart file)";
    if (std::string change = definition_change(buf, now); !change.empty()) return change;
    if (n != length(now, true))
        return "has length " + std::to_string(n) + ", a record of grid " + std::to_string(now.grid) + " has " +
               std::to_string(length(now, true)) + " (damaged restart file)";
    const long cells = static_cast<long>(now.grid) * now.grid * now.grid;
    if (std::string bad = body_values(buf + kHeader, cells, now.precision); !bad.empty()) return bad;
    if (now.contact_model == "none") return "";
    return contact_values(buf + kHeader + cells + ParticleSolver::kLedgerDoubles, now.max_contacts);
}

}  // namespace ibd::lig::record
