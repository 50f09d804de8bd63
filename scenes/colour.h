// Colours as lighting formats give them (CIE 1931 chromaticity, sampled spectra, black-body
// temperatures) turned into the linear RGB hrad solves in.
#pragma once

#include <optional>
#include <span>
#include <string>

#include "scenes/vec3.h"

namespace hrad {

// What a loader makes of a reflectance >= 1 in a file (with a warning): as reflective as a
// real material gets, still below 1 as the solver needs.
inline constexpr double kMaxReflectance = 0.999;

// A CIE 1931 (x, y) chromaticity; the default is equal-energy white (MGF's neutral).
struct Chromaticity {
  double x = 1.0 / 3, y = 1.0 / 3;
  bool Neutral() const { return x == 1.0 / 3 && y == 1.0 / 3; }
};

// The chromaticity of a spectrum sampled at `values.size()` evenly spaced wavelengths from
// `min_nm` to `max_nm` (linearly interpolated between samples, zero outside), integrated
// against the CIE 1931 2-degree observer at 10 nm over 380-780 nm. Empty when the spectrum
// has no visible energy (all zero, negative, or outside the band).
std::optional<Chromaticity> SpectrumChromaticity(double min_nm, double max_nm,
                                                 std::span<const double> values);

// The chromaticity of a black body at `kelvin` (Planck's law over the same band).
std::optional<Chromaticity> BlackBodyChromaticity(double kelvin);

// Mixes colours with the weights MGF's cmix gives: each colour counted at unit luminance, so
// the result's XYZ is the weighted sum of x/y, 1, z/y. Empty if the weights sum to <= 0.
std::optional<Chromaticity> Mix(std::span<const double> weights,
                                std::span<const Chromaticity> colours);

// What ToRgb changed to make a colour hrad can use.
struct RgbClip {
  bool desaturated = false;  // outside the RGB gamut: moved toward white at equal luminance
  double saturation = 1;     // the fraction of the colour's distance from white kept
};

// Luminance Y in `colour` as linear RGB on the sRGB (ITU-R BT.709) primaries with
// equal-energy white (so uncoloured is grey), whose luminance is exactly Y. A colour outside
// the gamut is desaturated, toward white at the same luminance, just enough that no channel
// is negative and, where `ceiling` > 0, none exceeds about `ceiling` (grey when Y itself
// reaches it): a reflectance stays below 1 while its luminance (what the solve conserves)
// is kept.
Rgb ToRgb(const Chromaticity& colour, double Y, double ceiling, RgbClip* clip = nullptr);

// The inverse of ToRgb inside the gamut: the chromaticity of linear RGB `rgb` (non-negative,
// not all zero) and its luminance. Grey gives equal-energy white exactly.
Chromaticity FromRgb(const Rgb& rgb, double* luminance);

}  // namespace hrad
