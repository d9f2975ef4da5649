// The forward-mode dual numbers behind the vehicle's K and C: every operation's gradient against
// its analytic derivative, with an odd input count so the last lane holds one derivative and one
// padding slot, which must stay zero through every operation.
#include <catch2/catch.hpp>

#include <cmath>

#include "vehicle_dual.hpp"

namespace {

using D3 = mbobs::vehicle::detail::Dual<3>;  // its functions are found by argument-dependent lookup
using mbobs::vehicle::detail::V3;

void requireGradient(const D3& f, double value, double dx, double dy, double dz) {
  CHECK(f.v == Approx(value).epsilon(1e-14));
  CHECK(f.derivative(0) == Approx(dx).epsilon(1e-13).margin(1e-15));
  CHECK(f.derivative(1) == Approx(dy).epsilon(1e-13).margin(1e-15));
  CHECK(f.derivative(2) == Approx(dz).epsilon(1e-13).margin(1e-15));
  REQUIRE(D3::kLanes == 2);
  CHECK(f.d[1][1] == 0.0);  // the padding slot after the third derivative
}

}  // namespace

TEST_CASE("vehicle dual: arithmetic and functions carry exact gradients, padding stays zero", "[vehicle][dual]") {
  const double x0 = 0.7, y0 = -1.3, z0 = 2.1;
  const D3 x = D3::variable(x0, 0), y = D3::variable(y0, 1), z = D3::variable(z0, 2);

  requireGradient(x * y / z, x0 * y0 / z0, y0 / z0, x0 / z0, -x0 * y0 / (z0 * z0));
  requireGradient(x + y - z, x0 + y0 - z0, 1.0, 1.0, -1.0);
  requireGradient(-x, -x0, -1.0, 0.0, 0.0);
  requireGradient(3.0 * x - y / 2.0 + 1.0, 3.0 * x0 - y0 / 2.0 + 1.0, 3.0, -0.5, 0.0);
  requireGradient(2.0 / z, 2.0 / z0, 0.0, 0.0, -2.0 / (z0 * z0));
  requireGradient(sqrt(z) * exp(x), std::sqrt(z0) * std::exp(x0), std::sqrt(z0) * std::exp(x0), 0.0,
                  0.5 / std::sqrt(z0) * std::exp(x0));
  requireGradient(tanh(y), std::tanh(y0), 0.0, 1.0 - std::tanh(y0) * std::tanh(y0), 0.0);
  requireGradient(atan(x * z), std::atan(x0 * z0), z0 / (1.0 + x0 * x0 * z0 * z0), 0.0,
                  x0 / (1.0 + x0 * x0 * z0 * z0));
  requireGradient(asin(x), std::asin(x0), 1.0 / std::sqrt(1.0 - x0 * x0), 0.0, 0.0);
  requireGradient(abs(y), std::abs(y0), 0.0, -1.0, 0.0);
  requireGradient(variation(x * y), 0.0, y0, x0, 0.0);

  D3 sum = x;
  sum += y * y;
  sum -= z;
  requireGradient(sum, x0 + y0 * y0 - z0, 1.0, 2.0 * y0, -1.0);
}

TEST_CASE("vehicle dual: 3-vector cross and dot products differentiate component-wise", "[vehicle][dual]") {
  const double sv = 0.4, tv = -0.9, cv = 1.6;
  const D3 s = D3::variable(sv, 0), t = D3::variable(tv, 1), c = D3::variable(cv, 2);
  const V3<D3> a{s, 2.0 * s, c}, b{D3(1.0), t, s * s};
  // a · b = s + 2 s t + c s².
  requireGradient(dot(a, b), sv + 2.0 * sv * tv + cv * sv * sv, 1.0 + 2.0 * tv + 2.0 * cv * sv, 2.0 * sv,
                  sv * sv);
  // (a × b).x = 2s · s² − c t = 2s³ − c t.
  const V3<D3> n = cross(a, b);
  requireGradient(n.x, 2.0 * sv * sv * sv - cv * tv, 6.0 * sv * sv, -cv, -tv);
  // (a × b).y = c − s³.
  requireGradient(n.y, cv - sv * sv * sv, -3.0 * sv * sv, 0.0, 1.0);
  // (a × b).z = s t − 2s.
  requireGradient(n.z, sv * tv - 2.0 * sv, tv - 2.0, sv, 0.0);
}
