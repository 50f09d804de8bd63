// Colour conversions: the CIE 1931 observer at 10 nm, Planck's law, and a gamut clip that
// desaturates at constant luminance.
#include "scenes/colour.h"

#include <array>
#include <cmath>

namespace hrad {
namespace {

// CIE 1931 2-degree colour-matching functions, 380 to 780 nm every 10 nm.
constexpr int kSamples = 41;
constexpr double kFirstNm = 380, kStepNm = 10;
constexpr std::array<double, kSamples> kXBar = {
    0.001368, 0.004243, 0.01431, 0.04351, 0.13438, 0.2839,  0.34828, 0.3362,  0.2908,
    0.19536,  0.09564,  0.03201, 0.0049,  0.0093,  0.06327, 0.1655,  0.2904,  0.43345,
    0.5945,   0.7621,   0.9163,  1.0263,  1.0622,  1.0026,  0.85445, 0.6424,  0.4479,
    0.2835,   0.1649,   0.0874,  0.04677, 0.0227,  0.01136, 0.00579, 0.0029,  0.00144,
    0.00069,  0.000332, 0.000166, 8.3e-05, 4.2e-05};
constexpr std::array<double, kSamples> kYBar = {
    3.9e-05, 0.00012, 0.000396, 0.00121, 0.004,   0.0116,  0.023,    0.038,   0.06,
    0.09098, 0.13902, 0.20802,  0.323,   0.503,   0.71,    0.862,    0.954,   0.99495,
    0.995,   0.952,   0.87,     0.757,   0.631,   0.503,   0.381,    0.265,   0.175,
    0.107,   0.061,   0.032,    0.017,   0.00821, 0.004102, 0.002091, 0.001047, 0.00052,
    0.000249, 0.00012, 6e-05,   3e-05,   1.5e-05};
constexpr std::array<double, kSamples> kZBar = {
    0.00645, 0.02005, 0.06785, 0.2074,  0.6456,  1.3856,  1.74706, 1.77211, 1.6692,
    1.28764, 0.81295, 0.46518, 0.272,   0.1582,  0.07825, 0.04216, 0.0203,  0.00875,
    0.0039,  0.0021,  0.00165, 0.0011,  0.0008,  0.00034, 0.00019, 5e-05,   2e-05,
    0,       0,       0,       0,       0,       0,       0,       0,       0,
    0,       0,       0,       0,       0};

std::optional<Chromaticity> FromSamples(const std::array<double, kSamples>& s) {
  double X = 0, Y = 0, Z = 0;
  for (int i = 0; i < kSamples; ++i) {
    X += kXBar[i] * s[i];
    Y += kYBar[i] * s[i];
    Z += kZBar[i] * s[i];
  }
  const double sum = X + Y + Z;
  if (!(sum > 0) || !(Y > 0) || !std::isfinite(sum)) return std::nullopt;
  return Chromaticity{X / sum, Y / sum};
}

using Mat3 = std::array<std::array<double, 3>, 3>;

Mat3 Inverse(const Mat3& a) {
  const auto cof = [&a](int r0, int r1, int c0, int c1) {
    return a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0];
  };
  const double det =
      a[0][0] * cof(1, 2, 1, 2) - a[0][1] * cof(1, 2, 0, 2) + a[0][2] * cof(1, 2, 0, 1);
  Mat3 inv;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
      inv[i][j] = cof(r0, r1, c0, c1) / det;  // cyclic order gives the cofactor's sign
    }
  }
  return inv;
}

struct RgbSpace {
  Mat3 to_xyz, from_xyz;
};

// sRGB's primaries, scaled so that r = g = b = 1 is equal-energy white, XYZ = (1, 1, 1).
const RgbSpace& Space() {
  static const RgbSpace space = [] {
    const double primaries[3][2] = {{0.64, 0.33}, {0.30, 0.60}, {0.15, 0.06}};
    Mat3 p;  // columns: the primaries' XYZ at Y = 1
    for (int c = 0; c < 3; ++c) {
      const double x = primaries[c][0], y = primaries[c][1];
      p[0][c] = x / y;
      p[1][c] = 1;
      p[2][c] = (1 - x - y) / y;
    }
    const Mat3 inv = Inverse(p);
    RgbSpace s;
    for (int c = 0; c < 3; ++c) {
      const double scale = inv[c][0] + inv[c][1] + inv[c][2];
      for (int r = 0; r < 3; ++r) s.to_xyz[r][c] = p[r][c] * scale;
    }
    s.from_xyz = Inverse(s.to_xyz);
    return s;
  }();
  return space;
}

}  // namespace

std::optional<Chromaticity> SpectrumChromaticity(double min_nm, double max_nm,
                                                 std::span<const double> values) {
  const int n = static_cast<int>(values.size());
  if (n < 2 || !(max_nm > min_nm)) return std::nullopt;
  const double step = (max_nm - min_nm) / (n - 1);
  std::array<double, kSamples> s{};
  for (int i = 0; i < kSamples; ++i) {
    const double nm = kFirstNm + i * kStepNm;
    if (nm < min_nm || nm > max_nm) continue;
    const double at = (nm - min_nm) / step;
    const int k = std::min(static_cast<int>(at), n - 2);
    const double t = at - k;
    s[i] = std::fmax(0.0, values[k] * (1 - t) + values[k + 1] * t);
  }
  return FromSamples(s);
}

std::optional<Chromaticity> BlackBodyChromaticity(double kelvin) {
  if (!(kelvin > 0) || !std::isfinite(kelvin)) return std::nullopt;
  constexpr double kC2 = 1.4388e-2;  // m K: second radiation constant
  std::array<double, kSamples> s{};
  for (int i = 0; i < kSamples; ++i) {
    const double m = (kFirstNm + i * kStepNm) * 1e-9;
    // Relative to 500 nm, so that no temperature overflows or vanishes into zero.
    const double m0 = 500e-9;
    s[i] = std::pow(m0 / m, 5) * std::expm1(kC2 / (m0 * kelvin)) / std::expm1(kC2 / (m * kelvin));
    if (!std::isfinite(s[i])) s[i] = 0;
  }
  return FromSamples(s);
}

std::optional<Chromaticity> Mix(std::span<const double> weights,
                                std::span<const Chromaticity> colours) {
  double X = 0, Y = 0, Z = 0, total = 0;
  for (size_t i = 0; i < weights.size() && i < colours.size(); ++i) {
    const Chromaticity& c = colours[i];
    X += weights[i] * c.x / c.y;
    Y += weights[i];
    Z += weights[i] * (1 - c.x - c.y) / c.y;
    total += weights[i];
  }
  const double sum = X + Y + Z;
  if (!(total > 0) || !(sum > 0) || !(Y > 0)) return std::nullopt;
  return Chromaticity{X / sum, Y / sum};
}

Rgb ToRgb(const Chromaticity& colour, double Y, double ceiling, RgbClip* clip) {
  if (clip != nullptr) *clip = {};
  if (colour.Neutral() || !(Y > 0)) return {Y, Y, Y};  // a bad value stays visible as it is
  if (ceiling > 0 && Y >= ceiling) {  // only grey stays below the ceiling
    if (clip != nullptr) *clip = {true, 0};
    return {Y, Y, Y};
  }
  const RgbSpace& s = Space();
  const double xyz[3] = {colour.x / colour.y * Y, Y, (1 - colour.x - colour.y) / colour.y * Y};
  Rgb rgb;
  for (int c = 0; c < 3; ++c) {
    rgb[c] = s.from_xyz[c][0] * xyz[0] + s.from_xyz[c][1] * xyz[1] + s.from_xyz[c][2] * xyz[2];
  }
  // White at the same luminance is (Y, Y, Y); rgb = Y + d. Keep the largest fraction t of d
  // with every channel in [0, ceiling).
  double t = 1;
  for (int c = 0; c < 3; ++c) {
    const double d = rgb[c] - Y;
    if (rgb[c] < 0) t = std::fmin(t, Y / -d);
    if (ceiling > Y && rgb[c] >= ceiling) {
      // Just below the ceiling: the next double down from the exact crossing.
      t = std::fmin(t, std::nextafter((ceiling - Y) / d, 0.0));
    }
  }
  if (t < 1) {
    for (int c = 0; c < 3; ++c) rgb[c] = Y + (rgb[c] - Y) * t;
  }
  for (double& v : rgb) v = std::fmax(0.0, v);  // a primary's own chromaticity leaves -1e-17
  // Rounding at the gamut's edge is no repair.
  if (t < 1 - 1e-9 && clip != nullptr) *clip = {true, t};
  return rgb;
}

Chromaticity FromRgb(const Rgb& rgb, double* luminance) {
  const RgbSpace& s = Space();
  double xyz[3];
  for (int r = 0; r < 3; ++r) {
    xyz[r] = s.to_xyz[r][0] * rgb[0] + s.to_xyz[r][1] * rgb[1] + s.to_xyz[r][2] * rgb[2];
  }
  if (luminance != nullptr) *luminance = rgb[0] == rgb[1] && rgb[1] == rgb[2] ? rgb[0] : xyz[1];
  if (rgb[0] == rgb[1] && rgb[1] == rgb[2]) return {};
  const double sum = xyz[0] + xyz[1] + xyz[2];
  return {xyz[0] / sum, xyz[1] / sum};
}

}  // namespace hrad
