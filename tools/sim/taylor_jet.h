#pragma once
/// Truncated Taylor series in time, for exact derivatives of the simulated
/// motion (docs/simulator.md "Exact sensors").
///
/// A Jet<N> holds the Taylor coefficients c[0..N] of a function of time t
/// about t0: f(t0 + h) = sum_k c[k] h^k + O(h^(N+1)), so c[0] = f, c[1] = f',
/// c[2] = f'' / 2. Arithmetic on jets is exact up to order N: evaluating any
/// smooth formula with jet arguments gives the jet of the result. Every
/// simulator formula (terrain height, commands, xi, the motion ODE) is a
/// template on its scalar so that it runs on double (integration) and on
/// Jet<N> (sensor derivatives).
#include <array>
#include <cmath>

namespace skidvio::sim {

template <int N>
struct Jet {
  static_assert(N >= 0, "Jet order must be non-negative");
  std::array<double, N + 1> c{};

  Jet() = default;
  /// A constant (derivatives zero). Implicit so formulas can mix constants.
  Jet(double value) { c[0] = value; }  // NOLINT(google-explicit-constructor)

  /// The jet of t itself about t0: [t0, 1, 0, ...].
  static Jet variable(double t0) {
    Jet j(t0);
    if constexpr (N >= 1) j.c[1] = 1.0;
    return j;
  }
  double value() const { return c[0]; }
  /// k-th time derivative (k <= N): k! c[k].
  double derivative(int k) const {
    double f = 1.0;
    for (int i = 2; i <= k; ++i) f *= i;
    return f * c[static_cast<std::size_t>(k)];
  }

  Jet& operator+=(const Jet& b) {
    for (int k = 0; k <= N; ++k) c[k] += b.c[k];
    return *this;
  }
  Jet& operator-=(const Jet& b) {
    for (int k = 0; k <= N; ++k) c[k] -= b.c[k];
    return *this;
  }
  Jet& operator*=(double s) {
    for (int k = 0; k <= N; ++k) c[k] *= s;
    return *this;
  }
};

template <int N>
Jet<N> operator-(Jet<N> a) {
  for (double& x : a.c) x = -x;
  return a;
}
template <int N>
Jet<N> operator+(Jet<N> a, const Jet<N>& b) {
  return a += b;
}
template <int N>
Jet<N> operator-(Jet<N> a, const Jet<N>& b) {
  return a -= b;
}
template <int N>
Jet<N> operator+(Jet<N> a, double b) {
  a.c[0] += b;
  return a;
}
template <int N>
Jet<N> operator+(double b, Jet<N> a) {
  a.c[0] += b;
  return a;
}
template <int N>
Jet<N> operator-(Jet<N> a, double b) {
  a.c[0] -= b;
  return a;
}
template <int N>
Jet<N> operator-(double b, const Jet<N>& a) {
  Jet<N> r = -a;
  r.c[0] += b;
  return r;
}
template <int N>
Jet<N> operator*(Jet<N> a, double s) {
  return a *= s;
}
template <int N>
Jet<N> operator*(double s, Jet<N> a) {
  return a *= s;
}
/// Cauchy product.
template <int N>
Jet<N> operator*(const Jet<N>& a, const Jet<N>& b) {
  Jet<N> r;
  for (int k = 0; k <= N; ++k) {
    double s = 0.0;
    for (int i = 0; i <= k; ++i) s += a.c[i] * b.c[k - i];
    r.c[k] = s;
  }
  return r;
}
template <int N>
Jet<N> operator/(const Jet<N>& a, const Jet<N>& b) {
  Jet<N> q;
  for (int k = 0; k <= N; ++k) {
    double s = a.c[k];
    for (int i = 1; i <= k; ++i) s -= b.c[i] * q.c[k - i];
    q.c[k] = s / b.c[0];
  }
  return q;
}
template <int N>
Jet<N> operator/(const Jet<N>& a, double b) {
  return a * (1.0 / b);
}
template <int N>
Jet<N> operator/(double a, const Jet<N>& b) {
  return Jet<N>(a) / b;
}

template <int N>
Jet<N> exp(const Jet<N>& a) {
  Jet<N> e;
  e.c[0] = std::exp(a.c[0]);
  for (int k = 1; k <= N; ++k) {
    double s = 0.0;
    for (int i = 1; i <= k; ++i) s += i * a.c[i] * e.c[k - i];
    e.c[k] = s / k;
  }
  return e;
}
template <int N>
Jet<N> sqrt(const Jet<N>& a) {
  Jet<N> r;
  r.c[0] = std::sqrt(a.c[0]);
  for (int k = 1; k <= N; ++k) {
    double s = a.c[k];
    for (int i = 1; i < k; ++i) s -= r.c[i] * r.c[k - i];
    r.c[k] = s / (2.0 * r.c[0]);
  }
  return r;
}
/// sin and cos together (their recurrences are coupled).
template <int N>
void sincos(const Jet<N>& a, Jet<N>& s, Jet<N>& co) {
  s.c[0] = std::sin(a.c[0]);
  co.c[0] = std::cos(a.c[0]);
  for (int k = 1; k <= N; ++k) {
    double ss = 0.0, cc = 0.0;
    for (int i = 1; i <= k; ++i) {
      ss += i * a.c[i] * co.c[k - i];
      cc -= i * a.c[i] * s.c[k - i];
    }
    s.c[k] = ss / k;
    co.c[k] = cc / k;
  }
}
template <int N>
Jet<N> sin(const Jet<N>& a) {
  Jet<N> s, c;
  sincos(a, s, c);
  return s;
}
template <int N>
Jet<N> cos(const Jet<N>& a) {
  Jet<N> s, c;
  sincos(a, s, c);
  return c;
}

/// The jet of d/dt f: one order less is known; the top coefficient is unknown
/// and set to zero, so callers evaluate with one order to spare.
template <int N>
Jet<N> derivativeJet(const Jet<N + 1>& a) {
  Jet<N> d;
  for (int k = 0; k <= N; ++k) d.c[k] = (k + 1) * a.c[k + 1];
  return d;
}
/// Same jet, one order more (the new top coefficient zero).
template <int N>
Jet<N + 1> raiseOrder(const Jet<N>& a) {
  Jet<N + 1> r;
  for (int k = 0; k <= N; ++k) r.c[k] = a.c[k];
  return r;
}

// Scalar helpers that work on double and on Jet alike.
inline double valueOf(double x) { return x; }
template <int N>
double valueOf(const Jet<N>& x) {
  return x.c[0];
}
inline void sincos(double a, double& s, double& c) {
  s = std::sin(a);
  c = std::cos(a);
}

/// Quintic smootherstep on [0, 1] (clamped outside): 6u^5 - 15u^4 + 10u^3;
/// first and second derivatives vanish at both ends, so chains are C2.
template <class T>
T smootherstep(const T& u) {
  if (valueOf(u) <= 0.0) return T(0.0);
  if (valueOf(u) >= 1.0) return T(1.0);
  return u * u * u * (u * (u * 6.0 - 15.0) + 10.0);
}

/// Septic smoothstep on [0, 1] (clamped outside): 35u^4 - 84u^5 + 70u^6 - 20u^7;
/// derivatives up to the third vanish at both ends (C3 chains).
template <class T>
T smoothstep7(const T& u) {
  if (valueOf(u) <= 0.0) return T(0.0);
  if (valueOf(u) >= 1.0) return T(1.0);
  const T u2 = u * u;
  return u2 * u2 * (u * (u * (u * -20.0 + 70.0) - 84.0) + 35.0);
}

}  // namespace skidvio::sim
