// Internal temperature fields as VTK XML structured grids (.vts), one file per particle or a
// multi-block of many, placed in world coordinates.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "ibd/solver.hpp"

namespace ibd::io {

// Placement of a particle's body frame in the world: x_world = position + R(q) x_body.
struct Placement {
    Vec3 position{0, 0, 0};
    std::array<double, 4> quaternion{1, 0, 0, 0};  // w, x, y, z
};

struct FieldBlock {
    const ParticleSolver* solver = nullptr;
    Placement placement;
    long id = 0;
};

bool vtk_available();
// Writes one .vts (one block) or a .vtm with its .vts pieces (several). Returns false and sets
// `error` when the writer is missing or the file cannot be written.
bool write_fields(const std::string& path, const std::vector<FieldBlock>& blocks, std::string& error);


}  // namespace ibd::io
