#pragma once
/// Forward-mode differentiation for the vehicle's force Jacobians: a Dual<N> carries a value and
/// its gradient with respect to N inputs, and every operation applies the chain rule, so the
/// corner forces written once as templates (vehicle_corner.hpp) give K = −∂Q/∂q and C = −∂Q/∂q̇
/// exact to rounding. A 3-vector type V3<T> works for T = double and T = Dual<N> alike.
/// Plain values on the stack: no allocation, thread-safe. Internal to the vehicle model.
#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>

namespace mbobs::vehicle::detail {

/// Two derivatives a lane. The derivative loops are written on lanes, not on doubles, so they run
/// two-wide at any optimization level: GCC's -O2 vectorizer left the double loops of a Dual<19>
/// scalar, and the vehicle's step took twice its -O3 time in -O2 builds (RelWithDebInfo,
/// distribution flags). Sixteen bytes is SSE2 on x86-64 and NEON on AArch64: no flag changes the ABI.
using Lanes = double __attribute__((vector_size(16)));
constexpr int kLaneWidth = 2;
// -O2 does not unroll a loop of ten lanes, -O3 does; unrolled, the two run at the same speed.
#define MBOBS_DUAL_LANES _Pragma("GCC unroll 16")

template <int N>
struct Dual {
  /// N derivatives in lanes; for odd N the last lane's second slot is padding, and stays zero
  /// (every operation maps zero derivatives to zero).
  static constexpr std::size_t kLanes = (static_cast<std::size_t>(N) + kLaneWidth - 1) / kLaneWidth;
  double v;
  std::array<Lanes, kLanes> d;

  Dual() : v(0.0), d{} {}
  Dual(double value) : v(value), d{} {}  // NOLINT(google-explicit-constructor): constants mix freely
  /// A value whose derivative lanes are left unwritten, for the operations below that write every
  /// lane: zeroing them first cost a memset per temporary at -O2, where it is not optimized away.
  struct Unset {};
  Dual(double value, Unset) : v(value) {}  // NOLINT(cppcoreguidelines-pro-type-member-init)
  static Dual variable(double value, int i) {
    Dual out(value);
    out.d[static_cast<std::size_t>(i / kLaneWidth)][i % kLaneWidth] = 1.0;
    return out;
  }
  /// ∂/∂(input i), 0 ≤ i < N.
  double derivative(int i) const { return d[static_cast<std::size_t>(i / kLaneWidth)][i % kLaneWidth]; }
};

template <class T>
struct IsDual : std::false_type {};
template <int N>
struct IsDual<Dual<N>> : std::true_type {};

inline double value(double x) { return x; }
template <int N>
inline double value(const Dual<N>& x) { return x.v; }

/// x − value(x): the part of x that carries derivatives (0 for a double).
inline double variation(double) { return 0.0; }
template <int N>
inline Dual<N> variation(const Dual<N>& x) {
  Dual<N> out = x;
  out.v = 0.0;
  return out;
}

template <int N>
inline Dual<N> chain(const Dual<N>& a, double v, double slope) {
  Dual<N> r(v, typename Dual<N>::Unset{});
  MBOBS_DUAL_LANES for (std::size_t k = 0; k < Dual<N>::kLanes; ++k) r.d[k] = slope * a.d[k];
  return r;
}
template <int N>
inline Dual<N> operator+(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r(a.v + b.v, typename Dual<N>::Unset{});
  MBOBS_DUAL_LANES for (std::size_t k = 0; k < Dual<N>::kLanes; ++k) r.d[k] = a.d[k] + b.d[k];
  return r;
}
template <int N>
inline Dual<N> operator-(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r(a.v - b.v, typename Dual<N>::Unset{});
  MBOBS_DUAL_LANES for (std::size_t k = 0; k < Dual<N>::kLanes; ++k) r.d[k] = a.d[k] - b.d[k];
  return r;
}
template <int N>
inline Dual<N> operator-(const Dual<N>& a) {
  return chain(a, -a.v, -1.0);
}
template <int N>
inline Dual<N> operator*(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r(a.v * b.v, typename Dual<N>::Unset{});
  MBOBS_DUAL_LANES for (std::size_t k = 0; k < Dual<N>::kLanes; ++k) r.d[k] = a.d[k] * b.v + a.v * b.d[k];
  return r;
}
template <int N>
inline Dual<N> operator/(const Dual<N>& a, const Dual<N>& b) {
  const double q = a.v / b.v;
  Dual<N> r(q, typename Dual<N>::Unset{});
  MBOBS_DUAL_LANES for (std::size_t k = 0; k < Dual<N>::kLanes; ++k) r.d[k] = (a.d[k] - q * b.d[k]) / b.v;
  return r;
}
template <int N> inline Dual<N> operator+(const Dual<N>& a, double b) { return chain(a, a.v + b, 1.0); }
template <int N> inline Dual<N> operator+(double a, const Dual<N>& b) { return chain(b, a + b.v, 1.0); }
template <int N> inline Dual<N> operator-(const Dual<N>& a, double b) { return chain(a, a.v - b, 1.0); }
template <int N> inline Dual<N> operator-(double a, const Dual<N>& b) { return chain(b, a - b.v, -1.0); }
template <int N> inline Dual<N> operator*(const Dual<N>& a, double b) { return chain(a, a.v * b, b); }
template <int N> inline Dual<N> operator*(double a, const Dual<N>& b) { return chain(b, a * b.v, a); }
template <int N> inline Dual<N> operator/(const Dual<N>& a, double b) { return chain(a, a.v / b, 1.0 / b); }
template <int N> inline Dual<N> operator/(double a, const Dual<N>& b) {
  return chain(b, a / b.v, -a / (b.v * b.v));
}
template <int N> inline Dual<N>& operator+=(Dual<N>& a, const Dual<N>& b) { return a = a + b; }
template <int N> inline Dual<N>& operator-=(Dual<N>& a, const Dual<N>& b) { return a = a - b; }

template <int N> inline Dual<N> sqrt(const Dual<N>& a) {
  const double s = std::sqrt(a.v);
  return chain(a, s, 0.5 / s);
}
template <int N> inline Dual<N> tanh(const Dual<N>& a) {
  const double t = std::tanh(a.v);
  return chain(a, t, 1.0 - t * t);
}
template <int N> inline Dual<N> atan(const Dual<N>& a) { return chain(a, std::atan(a.v), 1.0 / (1.0 + a.v * a.v)); }
template <int N> inline Dual<N> asin(const Dual<N>& a) { return chain(a, std::asin(a.v), 1.0 / std::sqrt(1.0 - a.v * a.v)); }
template <int N> inline Dual<N> exp(const Dual<N>& a) {
  const double e = std::exp(a.v);
  return chain(a, e, e);
}
/// |a|, with gradient sgn(a) (0 at a = 0).
template <int N> inline Dual<N> abs(const Dual<N>& a) {
  return chain(a, std::abs(a.v), a.v > 0.0 ? 1.0 : (a.v < 0.0 ? -1.0 : 0.0));
}

using std::abs;
using std::asin;
using std::atan;
using std::exp;
using std::sqrt;
using std::tanh;

/// A 3-vector of T (double or Dual).
template <class T>
struct V3 {
  T x{}, y{}, z{};
  T operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
};

template <class T> inline V3<T> operator+(const V3<T>& a, const V3<T>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class T> inline V3<T> operator-(const V3<T>& a, const V3<T>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class T> inline V3<T> operator-(const V3<T>& a) { return {-a.x, -a.y, -a.z}; }
template <class T, class S> inline V3<T> operator*(const S& s, const V3<T>& a) { return {s * a.x, s * a.y, s * a.z}; }
template <class T> inline V3<T>& operator+=(V3<T>& a, const V3<T>& b) { return a = a + b; }
template <class T> inline T dot(const V3<T>& a, const V3<T>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T> inline V3<T> cross(const V3<T>& a, const V3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// A constant vector lifted to T.
template <class T> inline V3<T> lift(double x, double y, double z) { return {T(x), T(y), T(z)}; }

}  // namespace mbobs::vehicle::detail

#undef MBOBS_DUAL_LANES  // used by the definitions above only
