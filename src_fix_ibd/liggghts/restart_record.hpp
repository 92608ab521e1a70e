// The per-atom record of fix ibd/superquadric: what one particle carries through a restart file
// and from rank to rank (docs/liggghts.md). Laid out and checked here, without LIGGGHTS, so that
// the checks are unit-tested and fuzzed on their own; the fix reads nothing of a record that
// check() has not passed.
//
// Layout, in doubles (every integer in it is exact in a double):
//   0       length of the record, this entry included (LIGGGHTS' convention for per-atom data)
//   1       format tag, kFormat
//   2       1 when a thermal body follows, 0 for an atom without one
//   3       grid (cells per direction)
//   4       precision: 0 double, 1 float
//   5       contact model: 32-bit hash of its name (model_id), 0 for none
//   6..10   shape: a, b, c (m), n1, n2 (the exponent of the x-y cross-section)
//   11..14  orientation quaternion w, x, y, z
//   15, 16  checksum of the record (these two entries read as 0) in two 32-bit halves
//   17...   with a body: ParticleSolver::pack (grid^3 temperatures, 4 ledger entries:
//           initial, boundary, source, generated), then, with a
//           contact model, the contact block: count, max_contacts x (partner key, ContactHistory).
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include "ibd/contact.hpp"
#include "ibd/geometry.hpp"
#include "ibd/solver.hpp"

namespace ibd::lig::record {

constexpr int kHeader = 17;
constexpr double kFormat = 466616322.0;  // 0x1BD00002: "ibd", version 2 (4 ledger entries)
constexpr int kContactRecord = 1 + ContactHistory::kPackedSize;  // partner key, history
constexpr int contact_block(int max_contacts) { return 1 + max_contacts * kContactRecord; }

// The part of the fix's definition of one atom that its record must match.
struct Definition {
    int grid = 0;
    Precision precision = Precision::Double;
    std::string contact_model = "none";
    int max_contacts = 0;    // contact slots per particle (the block's size); unused for none
    bool has_shape = false;  // the fix gives the atom a shape now (a thermal body)
    Shape shape;             // in metres, when has_shape
};

// 0 for "none", else a 32-bit hash of the name (table order does not matter).
std::uint32_t model_id(const std::string& contact_model);
// Doubles of a record for an atom defined as d, with or without a body.
int length(const Definition& d, bool with_body);
// Header entries 1..14 (the payload goes to buf + kHeader). Without a body d.shape may be unset.
void write_header(double* buf, const Definition& d, bool with_body, const std::array<double, 4>& q);
// After the payload: entry 0 = n and the checksum over the n doubles. Returns n.
int seal(double* buf, int n);
std::uint64_t checksum(const double* buf, int n);

// Empty when buf, of which `room` doubles may be read, holds a record the fix can read for an
// atom defined as `now`. Otherwise why not, phrased to follow "restart data ": the first of
// length out of bounds, wrong format, failed checksum, a definition that changed (grid,
// precision, contact_model, shape; named with both values), non-finite or out-of-range contents.
std::string check(const double* buf, long room, const Definition& now);

// Whether the length entry agrees with the length the record's own header implies (body flag,
// grid, contact model) and fits `room`. LIGGGHTS finds the records of the fixes stored after
// this one by the length entry alone: a failed record whose length does not agree must stop
// the run before those fixes read their data.
bool length_consistent(const double* buf, long room, int max_contacts);

// Accessors of a record that check() has passed.
inline bool has_body(const double* buf) { return buf[2] == 1; }
inline std::array<double, 4> quaternion(const double* buf) { return {buf[11], buf[12], buf[13], buf[14]}; }
inline const double* body(const double* buf) { return buf + kHeader; }
// The contact block of a record with a body of `state_size` doubles.
inline const double* contacts(const double* buf, std::size_t state_size) { return buf + kHeader + state_size; }

}  // namespace ibd::lig::record
