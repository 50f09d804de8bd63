// Colour conversions against published CIE values, and the gamut clip's promises: luminance
// kept, channels in range, the clip as small as it can be.
#include "scenes/colour.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hrad {
namespace {

// Luminance weights of the sRGB primaries under an equal-energy white.
double Luminance(const Rgb& c) {
  return 0.25622489959839356 * c[0] + 0.6781793842034806 * c[1] + 0.06559571619812583 * c[2];
}

TEST(Colour, BlackBodiesLieOnThePlanckianLocus) {
  // CIE 1931 chromaticities of black bodies (Wyszecki & Stiles); the 10 nm observer puts
  // them within 0.002.
  const struct {
    double kelvin, x, y;
  } locus[] = {{2856, 0.4476, 0.4074}, {4000, 0.3805, 0.3768}, {6500, 0.3135, 0.3237},
               {10000, 0.2807, 0.2884}};
  for (const auto& p : locus) {
    const auto c = BlackBodyChromaticity(p.kelvin);
    ASSERT_TRUE(c) << p.kelvin;
    EXPECT_NEAR(c->x, p.x, 2e-3) << p.kelvin;
    EXPECT_NEAR(c->y, p.y, 2e-3) << p.kelvin;
  }
  EXPECT_FALSE(BlackBodyChromaticity(0));
  EXPECT_FALSE(BlackBodyChromaticity(NAN));
}

TEST(Colour, SpectraIntegrateAgainstTheObserver) {
  // A flat spectrum is equal-energy white (the 10 nm table's sums agree to 3e-4).
  const std::vector<double> flat{1, 1};
  const auto white = SpectrumChromaticity(380, 780, flat);
  ASSERT_TRUE(white);
  EXPECT_NEAR(white->x, 1.0 / 3, 3e-4);
  EXPECT_NEAR(white->y, 1.0 / 3, 3e-4);
  // A narrow band at 580 nm lies on the spectral locus there: (0.5125, 0.4866).
  const std::vector<double> band{1, 1};
  const auto yellow = SpectrumChromaticity(579.9, 580.1, band);
  ASSERT_TRUE(yellow);
  EXPECT_NEAR(yellow->x, 0.5125, 1e-3);
  EXPECT_NEAR(yellow->y, 0.4866, 1e-3);
  // Only red: x grows.
  const std::vector<double> ramp{0, 0, 0, 1};
  EXPECT_GT(SpectrumChromaticity(400, 700, ramp)->x, 0.6);
  // Nothing visible: no colour.
  const std::vector<double> infrared{1, 1};
  EXPECT_FALSE(SpectrumChromaticity(900, 1000, infrared));
  const std::vector<double> dark{0, 0, 0};
  EXPECT_FALSE(SpectrumChromaticity(380, 780, dark));
}

TEST(Colour, MixingCountsEachColourAtUnitLuminance) {
  const Chromaticity red{0.64, 0.33}, green{0.30, 0.60};
  const std::vector<double> w{1, 1};
  const std::vector<Chromaticity> both{red, green};
  const auto m = Mix(w, both);
  ASSERT_TRUE(m);
  // XYZ of each at Y = 1, summed.
  const double X = 0.64 / 0.33 + 0.30 / 0.60, Y = 2, Z = 0.03 / 0.33 + 0.10 / 0.60;
  EXPECT_NEAR(m->x, X / (X + Y + Z), 1e-12);
  EXPECT_NEAR(m->y, Y / (X + Y + Z), 1e-12);
  const std::vector<double> none{0, 0};
  EXPECT_FALSE(Mix(none, both));
}

TEST(Colour, InGamutColoursRoundTripThroughRgb) {
  for (const Rgb& rgb : {Rgb{0.5, 0.2, 0.1}, Rgb{0.1, 0.7, 0.3}, Rgb{0.3, 0.3, 0.3}}) {
    double Y = 0;
    const Chromaticity c = FromRgb(rgb, &Y);
    RgbClip clip;
    const Rgb back = ToRgb(c, Y, 1, &clip);
    EXPECT_FALSE(clip.desaturated);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], rgb[k], 1e-12);
  }
}

TEST(Colour, OutOfGamutIsDesaturatedAtEqualLuminance) {
  // The colour: cxy 0.75 0.1 at rd 0.29 leaves the gamut (a red above 1, a negative
  // green): desaturated until every channel is in [0, 0.999), luminance kept.
  RgbClip clip;
  const Rgb rgb = ToRgb({0.75, 0.1}, 0.29, 0.999, &clip);
  EXPECT_TRUE(clip.desaturated);
  EXPECT_GT(clip.saturation, 0);
  EXPECT_LT(clip.saturation, 1);
  EXPECT_NEAR(Luminance(rgb), 0.29, 1e-12);
  for (double v : rgb) {
    EXPECT_GE(v, 0);
    EXPECT_LT(v, 0.999);
  }
  // Just enough: one channel sits at a limit.
  const double lo = std::fmin(rgb[0], std::fmin(rgb[1], rgb[2]));
  const double hi = std::fmax(rgb[0], std::fmax(rgb[1], rgb[2]));
  EXPECT_TRUE(lo < 1e-12 || hi > 0.999 - 1e-9) << rgb[0] << " " << rgb[1] << " " << rgb[2];
  // Emission has no ceiling: only the negative channel is cut.
  const Rgb glow = ToRgb({0.75, 0.1}, 5, 0, &clip);
  EXPECT_TRUE(clip.desaturated);
  EXPECT_NEAR(Luminance(glow), 5, 1e-9);
  EXPECT_GT(glow[0], 1);
}

}  // namespace
}  // namespace hrad
