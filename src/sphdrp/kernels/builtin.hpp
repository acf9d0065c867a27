#pragma once
// The built-in kernel shapes, exposed as templates so that tests can evaluate them in long
// double. Each constant carries its source; see docs/references.md and kernels/kernel.hpp.

#include <cmath>

namespace sphdrp::shapes {

/// Cubic spline M4 in Monaghan's form (Monaghan 1992), support 2:
/// 1 - 1.5 q^2 + 0.75 q^3 (q < 1), (2 - q)^3 / 4 (q < 2); sigma = 2/3, 10/(7 pi), 1/pi.
template <class T>
T cubic_w(T q) {
  if (q < T(1)) return T(1) - T(1.5) * q * q + T(0.75) * q * q * q;
  if (q < T(2)) {
    const T a = T(2) - q;
    return a * a * a / T(4);
  }
  return T(0);
}
template <class T>
T cubic_dwdq(T q) {
  if (q < T(1)) return T(-3) * q + T(2.25) * q * q;
  if (q < T(2)) {
    const T a = T(2) - q;
    return T(-0.75) * a * a;
  }
  return T(0);
}

template <class T>
T cubic_d2wdq2(T q) {
  if (q < T(1)) return T(-3) + T(4.5) * q;
  if (q < T(2)) return T(1.5) * (T(2) - q);
  return T(0);
}

/// Quintic spline M6 (Morris 1996), support 3: (3-q)^5 - 6(2-q)^5 + 15(1-q)^5, terms dropped
/// past q = 1 and 2; sigma = 1/120, 7/(478 pi), 1/(120 pi).
template <class T>
T quintic_w(T q) {
  T s = T(0);
  if (q < T(3)) {
    const T a = T(3) - q;
    s += a * a * a * a * a;
  }
  if (q < T(2)) {
    const T a = T(2) - q;
    s -= T(6) * a * a * a * a * a;
  }
  if (q < T(1)) {
    const T a = T(1) - q;
    s += T(15) * a * a * a * a * a;
  }
  return s;
}
template <class T>
T quintic_dwdq(T q) {
  T s = T(0);
  if (q < T(3)) {
    const T a = T(3) - q;
    s -= T(5) * a * a * a * a;
  }
  if (q < T(2)) {
    const T a = T(2) - q;
    s += T(30) * a * a * a * a;
  }
  if (q < T(1)) {
    const T a = T(1) - q;
    s -= T(75) * a * a * a * a;
  }
  return s;
}

template <class T>
T quintic_d2wdq2(T q) {
  T s = T(0);
  if (q < T(3)) {
    const T a = T(3) - q;
    s += T(20) * a * a * a;
  }
  if (q < T(2)) {
    const T a = T(2) - q;
    s -= T(120) * a * a * a;
  }
  if (q < T(1)) {
    const T a = T(1) - q;
    s += T(300) * a * a * a;
  }
  return s;
}

/// Wendland kernels (Wendland 1995; Dehnen & Aly 2012 Table 1), support 2, t = 1 - q/2.
/// 2D/3D forms: C2 t^4 (2q+1), C4 t^6 (35/12 q^2 + 3q + 1), C6 t^8 (4q^3 + 25/4 q^2 + 4q + 1).
/// 1D forms: C2 t^3 (1.5q + 1), C4 t^5 (2q^2 + 2.5q + 1), C6 t^7 (21/8 q^3 + 19/4 q^2 + 3.5q + 1).
/// Derivatives are written out by hand (product rule); tests check them by finite differences.
template <class T>
T ipow(T x, int n) {
  T r = T(1);
  for (int i = 0; i < n; ++i) r *= x;
  return r;
}

template <class T>
T wendland_w(int order, bool one_d, T q) {
  if (q >= T(2)) return T(0);
  const T t = T(1) - q / T(2);
  if (one_d) {
    switch (order) {
      case 2:
        return ipow(t, 3) * (T(1.5) * q + T(1));
      case 4:
        return ipow(t, 5) * (T(2) * q * q + T(2.5) * q + T(1));
      default:
        return ipow(t, 7) * (T(21) / T(8) * q * q * q + T(19) / T(4) * q * q + T(3.5) * q + T(1));
    }
  }
  switch (order) {
    case 2:
      return ipow(t, 4) * (T(2) * q + T(1));
    case 4:
      return ipow(t, 6) * (T(35) / T(12) * q * q + T(3) * q + T(1));
    default:
      return ipow(t, 8) * (T(4) * q * q * q + T(25) / T(4) * q * q + T(4) * q + T(1));
  }
}
template <class T>
T wendland_dwdq(int order, bool one_d, T q) {
  if (q >= T(2)) return T(0);
  const T t = T(1) - q / T(2);
  // d/dq t^n P(q) = t^(n-1) (-n/2 P + t P')
  auto combine = [&](int n, T p, T dp) { return ipow(t, n - 1) * (-T(n) / T(2) * p + t * dp); };
  if (one_d) {
    switch (order) {
      case 2:
        return combine(3, T(1.5) * q + T(1), T(1.5));
      case 4:
        return combine(5, T(2) * q * q + T(2.5) * q + T(1), T(4) * q + T(2.5));
      default:
        return combine(7, T(21) / T(8) * q * q * q + T(19) / T(4) * q * q + T(3.5) * q + T(1),
                       T(63) / T(8) * q * q + T(19) / T(2) * q + T(3.5));
    }
  }
  switch (order) {
    case 2:
      return combine(4, T(2) * q + T(1), T(2));
    case 4:
      return combine(6, T(35) / T(12) * q * q + T(3) * q + T(1), T(35) / T(6) * q + T(3));
    default:
      return combine(8, T(4) * q * q * q + T(25) / T(4) * q * q + T(4) * q + T(1), T(12) * q * q + T(12.5) * q + T(4));
  }
}

template <class T>
T wendland_d2wdq2(int order, bool one_d, T q) {
  if (q >= T(2)) return T(0);
  const T t = T(1) - q / T(2);
  // d^2/dq^2 t^n P(q) = t^(n-2) (n (n-1)/4 P - n t P' + t^2 P'')
  auto combine = [&](int n, T p, T dp, T d2p) {
    return ipow(t, n - 2) * (T(n * (n - 1)) / T(4) * p - T(n) * t * dp + t * t * d2p);
  };
  if (one_d) {
    switch (order) {
      case 2:
        return combine(3, T(1.5) * q + T(1), T(1.5), T(0));
      case 4:
        return combine(5, T(2) * q * q + T(2.5) * q + T(1), T(4) * q + T(2.5), T(4));
      default:
        return combine(7, T(21) / T(8) * q * q * q + T(19) / T(4) * q * q + T(3.5) * q + T(1),
                       T(63) / T(8) * q * q + T(19) / T(2) * q + T(3.5), T(63) / T(4) * q + T(19) / T(2));
    }
  }
  switch (order) {
    case 2:
      return combine(4, T(2) * q + T(1), T(2), T(0));
    case 4:
      return combine(6, T(35) / T(12) * q * q + T(3) * q + T(1), T(35) / T(6) * q + T(3), T(35) / T(6));
    default:
      return combine(8, T(4) * q * q * q + T(25) / T(4) * q * q + T(4) * q + T(1), T(12) * q * q + T(12.5) * q + T(4),
                     T(24) * q + T(12.5));
  }
}

/// Gaussian exp(-q^2) truncated at q = 3.
template <class T>
T gaussian_w(T q) {
  return q < T(3) ? std::exp(-q * q) : T(0);
}
template <class T>
T gaussian_dwdq(T q) {
  return q < T(3) ? T(-2) * q * std::exp(-q * q) : T(0);
}
template <class T>
T gaussian_d2wdq2(T q) {
  return q < T(3) ? (T(4) * q * q - T(2)) * std::exp(-q * q) : T(0);
}

}  // namespace sphdrp::shapes
