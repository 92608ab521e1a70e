#include "io/slice.hpp"

#include "ibd/json.hpp"
#include "ibd/kernel.hpp"

namespace ibd::io {

std::string central_slice_json(const ParticleSolver& s, double time) {
    const Metric& m = s.metric();
    const int n = m.n();
    const double h = m.h();
    std::string X = "[", Y = "[", T = "[";
    for (int i = 0; i <= n; ++i) {
        X += i ? ",[" : "[";
        Y += i ? ",[" : "[";
        for (int j = 0; j <= n; ++j) {
            const Vec3 x = map_to_body(m.unit_shape(), {-1 + i * h, -1 + j * h, 0.0});
            X += (j ? "," : "") + json_number(x[0] * s.scale());
            Y += (j ? "," : "") + json_number(x[1] * s.scale());
        }
        X += "]";
        Y += "]";
    }
    const int k0 = n % 2 ? n / 2 : n / 2 - 1, k1 = n / 2;
    for (int i = 0; i < n; ++i) {
        T += i ? ",[" : "[";
        for (int j = 0; j < n; ++j) {
            const double v = 0.5 * (s.value(cell_index(n, i, j, k0)) + s.value(cell_index(n, i, j, k1)));
            T += (j ? "," : "") + json_number(v);
        }
        T += "]";
    }
    JsonObject o;
    o.add("n", n).add("time", time).add_raw("X", X + "]").add_raw("Y", Y + "]").add_raw("T", T + "]");
    return o.str();
}

}  // namespace ibd::io
