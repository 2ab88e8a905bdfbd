#include "measure/orientational_order.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace superdem {

CubaticOrder cubatic_order(const SystemState& state) {
  CubaticOrder c;
  const std::size_t n = state.bodies.size();
  c.bodies = static_cast<std::int64_t>(n);
  if (n == 0) return c;
  std::array<double, 81> mean{};  // T̄_abcd at index 27a + 9b + 3c + d
  for (const Quat& q : state.bodies.orientation) {
    const Mat3 r = q.toRotationMatrix();  // columns: the body axes in space
    for (int axis = 0; axis < 3; ++axis) {
      const Vec3 e = r.col(axis);
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          for (int cc = 0; cc < 3; ++cc)
            for (int d = 0; d < 3; ++d)
              mean[27 * a + 9 * b + 3 * cc + d] += e(a) * e(b) * e(cc) * e(d);
    }
  }
  double norm2 = 0.0;
  for (double& t : mean) {
    t /= static_cast<double>(n);
    norm2 += t * t;
  }
  const double s4_squared = (norm2 - 9.0 / 5.0) / (6.0 / 5.0);
  c.s4 = std::sqrt(std::clamp(s4_squared, 0.0, 1.0));
  const double nn = static_cast<double>(n);
  c.s4_squared_unbiased = n > 1 ? (nn * s4_squared - 1.0) / (nn - 1.0) : 1.0;
  return c;
}

void to_json(nlohmann::json& j, const CubaticOrder& c) {
  j = {{"s4", c.s4},
       {"s4_squared_unbiased", c.s4_squared_unbiased},
       {"bodies", c.bodies},
       {"rule",
        "S4 = |<T> - T_iso| / |T_aligned - T_iso|, T = sum over body axes of e(x)e(x)e(x)e; "
        "1 aligned, about 1/sqrt(N) random"}};
}

}  // namespace superdem
