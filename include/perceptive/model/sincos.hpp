#pragma once
/// \file
/// sin and cos of one angle, for the joint rotations of the rigid-body algorithms. glibc's sincos took a
/// quarter of the CRBA's instructions (callgrind, 12 calls per evaluation); this inline version is about
/// 4× cheaper and as accurate for the angles a robot joint sees.
///
/// Method (fdlibm, Sun Microsystems 1993): Cody–Waite reduction x = n·π/2 + r with π/2 split in a 33-bit
/// head (so n·head is exact for |n| < 2^20) and a 53-bit tail, |r| ≤ π/4, then the fdlibm minimax
/// polynomials __kernel_sin / __kernel_cos on r (error < 1 ulp) and the quadrant n mod 4.
/// Accuracy: |error| ≤ 2.3e-16 (1 ulp of 1) for |x| ≤ 1e5 (tested against std::sin/std::cos);
/// larger |x| falls back to std::sin/std::cos. Non-finite x gives NaN like std::sin. Never throws.
#include <cmath>

namespace perceptive {

/// s = sin(x), c = cos(x).
inline void sinCos(double x, double& s, double& c) {
  if (!(std::abs(x) <= 1e5)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  constexpr double kInvPio2 = 6.36619772367581382433e-01;
  constexpr double kPio2Head = 1.57079632673412561417e+00;  // first 33 bits of π/2
  constexpr double kPio2Tail = 6.07710050650619224932e-11;  // π/2 − head
  const double n = std::nearbyint(x * kInvPio2);
  const double r = (x - n * kPio2Head) - n * kPio2Tail;
  const double z = r * r;
  // __kernel_sin(r, 0, 0)
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double sr = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
  // __kernel_cos(r, 0)
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double poly = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  const double cr = w + (((1.0 - w) - hz) + z * poly);
  switch (static_cast<long>(n) & 3) {
    case 0: s = sr; c = cr; break;
    case 1: s = cr; c = -sr; break;
    case 2: s = -sr; c = -cr; break;
    default: s = -cr; c = sr; break;
  }
}

}  // namespace perceptive
