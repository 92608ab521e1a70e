// The central slice xi_z = 0 (the body-frame plane z = 0) as JSON for post/ plots.
#pragma once
#include <string>

#include "ibd/solver.hpp"

namespace ibd::io {
// {"n":N,"time":t,"X":[[..]],"Y":[[..]],"T":[[..]]}: X, Y are the (N+1)^2 cell corners, T the
// N^2 cell values interpolated to the plane.
std::string central_slice_json(const ParticleSolver& s, double time);
}  // namespace ibd::io
