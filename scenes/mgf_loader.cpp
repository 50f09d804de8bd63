// MGF reader: the core entities by hand, each checked and located, curved primitives cut
// into polygons at a fixed resolution. The semantics are the MGF specification's, checked
// against its reference parser (LBNL's mgflib, in Radiance's src/cv/mgflib).
#include "scenes/mgf_loader.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string_view>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "scenes/colour.h"
#include "scenes/face_repair.h"
#include "scenes/mgf_primitives.h"
#include "scenes/mgf_syntax.h"
#include "scenes/mgf_transform.h"
#include "scenes/polygon.h"
#include "scenes/scene_text.h"

namespace hrad {
namespace {

using mgf::Affine;
using mgf::Entity;
using mgf::EntityReader;
using mgf::ExpectArgs;
using mgf::Fail;
using mgf::Number;
using mgf::Point;
using mgf::Power;
using mgf::Rotation;
using mgf::SelectContext;
using mgf::Then;
using mgf::Word;

namespace fs = std::filesystem;

// ed is luminous (lm/m^2); hrad wants W/m^2. 179 lm/W is the efficacy of equal-energy white
// light over the visible band, the factor Radiance's mgf2rad uses for the same conversion,
// so MGF scenes come out as bright as the reference translator makes them.
constexpr double kWhiteEfficacy = 179.0;

// Bounds on what one file can make, so that a runaway include fails, not hangs (those on
// copies and surfaces are MgfLimits).
constexpr int kMaxIncludes = 100000;  // files read, in all

// --- Contexts --------------------------------------------------------------------------

struct MgfVertex {
  Vec3 p;
  Vec3 n;  // zero: none
};

// What MGF materials hrad uses: diffuse reflectance and emittance, each with the colour in
// effect when it was set. sides, td, rs, ts and ir are checked and ignored: hrad surfaces
// are one-sided and diffuse.
struct MgfMaterial {
  std::string name;  // empty for the unnamed material
  double rd = 0, ed = 0;
  Chromaticity rd_colour, ed_colour;
  SourceLoc defined, rd_at, ed_at;
  long version = 0;  // new with every change: a surface takes the values of its time
};

// --- Reader ----------------------------------------------------------------------------

class MgfReader {
 public:
  MgfReader(const std::string& name, const MgfLimits& limits) : builder_(name), limits_(limits) {
    vertex_ = &unnamed_vertex_;
    colour_ = &unnamed_colour_;
    material_ = &unnamed_material_;
    unnamed_material_.version = ++clock_;
  }

  Scene Read(const std::string& path) {
    ReadFile(path, "scene file", {path}, 0);
    return std::move(builder_).Build({path});
  }

 private:
  using Handler = void (MgfReader::*)(const Entity&);

  void ReadFile(const std::string& path, const std::string& what, const SourceLoc& from,
                int depth) {
    const std::string text = ReadSceneText(path, what, from);
    const std::string file = path;
    const size_t xf_base = xf_.size();
    const size_t saved_base = xf_base_;
    const int saved_depth = depth_;
    xf_base_ = xf_base;
    depth_ = depth;
    EntityReader reader(text);
    std::vector<Word> words;
    while (reader.Next(words)) Dispatch({words, file});
    if (xf_.size() > xf_base) {
      throw SceneError(xf_[xf_base].at, "xf: not ended in this file (an 'xf' alone ends it)");
    }
    xf_base_ = saved_base;
    depth_ = saved_depth;
  }

  void Dispatch(const Entity& e) {
    static const std::unordered_map<std::string_view, Handler> handlers = {
        {"o", &MgfReader::Object},
        {"xf", &MgfReader::Transform},
        {"i", &MgfReader::Include},
        {"c", &MgfReader::ColourContext},
        {"cxy", &MgfReader::Cxy},
        {"cspec", &MgfReader::Spectrum},
        {"cct", &MgfReader::Spectrum},
        {"cmix", &MgfReader::ColourMix},
        {"m", &MgfReader::MaterialContext},
        {"rd", &MgfReader::Diffuse},
        {"ed", &MgfReader::Diffuse},
        {"sides", &MgfReader::IgnoredMaterial},
        {"td", &MgfReader::IgnoredMaterial},
        {"rs", &MgfReader::IgnoredMaterial},
        {"ts", &MgfReader::IgnoredMaterial},
        {"ir", &MgfReader::IgnoredMaterial},
        {"v", &MgfReader::VertexContext},
        {"p", &MgfReader::VertexValue},
        {"n", &MgfReader::VertexValue},
        {"f", &MgfReader::Face},
        {"fh", &MgfReader::FaceWithHoles},
        {"torus", &MgfReader::Torus},
        {"sph", &MgfReader::Sphere},
        {"cyl", &MgfReader::Cylinder},
        {"cone", &MgfReader::Cone},
        {"ring", &MgfReader::Ring},
        {"prism", &MgfReader::Prism},
    };
    const std::string_view keyword = e.keyword();
    if (keyword[0] == '#') return;  // a comment
    if (const auto it = handlers.find(keyword); it != handlers.end()) {
      (this->*(it->second))(e);
      return;
    }
    // As the reference parser does: an entity it does not know (or an IES luminaire, which
    // needs photometry hrad does not model) is skipped with a warning.
    const bool ies = keyword == "ies";
    builder_.Warn(e.At(0), "skipped-entity",
                  ies ? "'ies' skipped: hrad reads no IES luminaires (the light it would give is "
                        "missing)"
                      : "unknown entity '" + std::string(keyword) + "' skipped");
  }

  // --- Objects and transforms --------------------------------------------------------

  void Object(const Entity& e) {
    ExpectArgs(e, 0, 1, "o [name]");
    if (e.argc() == 1) {
      objects_.push_back(e.Arg(1));
    } else if (objects_.empty()) {
      Fail(e, 0, "ends an object, but none is open");
    } else {
      objects_.pop_back();
    }
    prefix_.clear();
    for (const std::string& o : objects_) prefix_ += (prefix_.empty() ? "" : "/") + o;
  }

  void Transform(const Entity& e) {
    if (e.argc() > 0) {
      PushTransform(ParseTransform(e, 1), e.At(0));
    } else if (xf_.size() <= xf_base_) {
      Fail(e, 0, "ends a transform, but none is open in this file");
    } else {
      xf_.pop_back();
    }
  }

  // The copies the transform arguments from words[first] on make: each argument acts on
  // the result of those before it; "-i N" repeats the arguments after it (up to the next
  // -i or -a) N times; "-a N" makes N copies, the k-th with those arguments applied k times.
  std::vector<Affine> ParseTransform(const Entity& e, size_t first) {
    std::vector<Affine> copies{Affine{}};
    Affine segment;
    long repeat = 1;
    int array = 0;  // N after "-a N"
    const auto close_segment = [&] {
      if (array > 0) {
        if (copies.size() * array > limits_.max_instances) Fail(e, 0, TooManyCopies());
        CountCopies(e.At(0), copies.size() * array);
        std::vector<Affine> next;
        for (const Affine& c : copies) {
          Affine step;
          for (int k = 0; k < array; ++k, step = Then(step, segment)) next.push_back(Then(c, step));
        }
        copies = std::move(next);
      } else {
        const Affine p = Power(segment, repeat);
        for (Affine& c : copies) c = Then(c, p);
      }
      segment = Affine{};
    };
    const auto numbers = [&](size_t k, size_t count) {
      if (k + count >= e.words.size()) {
        Fail(e, k,
             "'" + e.Arg(k) + "' needs " + std::to_string(count) + " number" +
                 (count > 1 ? "s" : ""));
      }
    };
    for (size_t k = first; k < e.words.size(); ++k) {
      const std::string_view a = e.words[k].text;
      Affine step;
      if (a == "-t") {
        numbers(k, 3);
        step.t = Point(e, k + 1);
        k += 3;
      } else if (a == "-rx" || a == "-ry" || a == "-rz") {
        numbers(k, 1);
        step = Rotation(a[2] - 'x', Number(e, ++k));
      } else if (a == "-s") {
        numbers(k, 1);
        const double s = Number(e, ++k);
        if (s == 0) Fail(e, k, "the scale factor must not be zero");
        for (int i = 0; i < 3; ++i) step.m[i][i] = s;
      } else if (a == "-mx" || a == "-my" || a == "-mz") {
        step.m[a[2] - 'x'][a[2] - 'x'] = -1;
      } else if (a == "-i" || a == "-a") {
        numbers(k, 1);
        const auto n = ParseInt(e.words[++k].text);
        if (!n || *n < (a == "-a" ? 1 : 0)) {
          Fail(e, k,
               std::string(a) + " needs a count " + (a == "-a" ? ">= 1" : ">= 0") + ", got '" +
                   e.Arg(k) + "'");
        }
        close_segment();
        repeat = a == "-i" ? *n : 1;
        array = a == "-a" ? *n : 0;
        continue;
      } else {
        Fail(e, k,
             "unknown transform argument '" + std::string(a) +
                 "' (expected -t, -rx, -ry, -rz, -s, -mx, -my, -mz, -i or -a)");
      }
      segment = Then(segment, step);
    }
    close_segment();
    return copies;
  }

  std::string TooManyCopies() const {
    return "xf arrays make more than " + std::to_string(limits_.max_instances) + " copies";
  }

  // Bounds the work of many transforms, each cheap, under a large array.
  void CountCopies(const SourceLoc& at, size_t n) {
    copy_work_ += n;
    if (copy_work_ > limits_.max_copy_work) {
      throw SceneError(at, "xf: transforms make more than " +
                               std::to_string(limits_.max_copy_work) + " copies in all");
    }
  }

  // Enters a transform context: its copies, each placed by every copy of the one enclosing.
  void PushTransform(const std::vector<Affine>& local, const SourceLoc& at) {
    if (Copies().size() * local.size() > limits_.max_instances) {
      throw SceneError(at, "xf: " + TooManyCopies());
    }
    CountCopies(at, Copies().size() * local.size());
    Context context{{}, at};
    for (const Affine& outer : Copies()) {
      for (const Affine& inner : local) context.copies.push_back(Then(inner, outer));
    }
    xf_.push_back(std::move(context));
  }

  const std::vector<Affine>& Copies() const { return xf_.empty() ? identity_ : xf_.back().copies; }

  void Include(const Entity& e) {
    if (e.argc() < 1) ExpectArgs(e, 1, 1, "i pathname [xform]");
    if (++includes_ > kMaxIncludes) {
      Fail(e, 1, "more than " + std::to_string(kMaxIncludes) + " files included in all");
    }
    if (depth_ >= kMgfMaxIncludeDepth) {
      Fail(e, 1,
           "includes nest deeper than " + std::to_string(kMgfMaxIncludeDepth) +
               " files (does a file include itself?)");
    }
    // Relative to the including file, as in mgflib.
    fs::path path(e.Arg(1));
    if (path.is_relative()) path = fs::path(e.file).parent_path() / path;
    const bool transformed = e.argc() > 1;
    if (transformed) PushTransform(ParseTransform(e, 2), e.At(0));
    ReadFile(path.string(), "included file '" + e.Arg(1) + "'", e.At(1), depth_ + 1);
    if (transformed) xf_.pop_back();
  }

  // --- Colours, materials and vertices -----------------------------------------------

  void ColourContext(const Entity& e) {
    colour_ = SelectContext(e, colours_, unnamed_colour_, "colour");
  }

  void Cxy(const Entity& e) {
    ExpectArgs(e, 2, 2, "cxy x y");
    const double x = Number(e, 1), y = Number(e, 2);
    if (!(x >= 0 && y > 0 && x + y <= 1)) {
      Fail(e, 1,
           "chromaticity must have x >= 0, y > 0 and x + y <= 1, got " + FormatNumber(x) + " " +
               FormatNumber(y));
    }
    *colour_ = {x, y};
  }

  // cct and cspec set the current colour's chromaticity from a spectrum, as mgflib does.
  void Spectrum(const Entity& e) {
    std::optional<Chromaticity> c;
    if (e.keyword() == "cct") {
      ExpectArgs(e, 1, 1, "cct temperature");
      const double kelvin = Number(e, 1);
      // mgflib's limit: below it a black body is hardly visible.
      if (kelvin < 1000) Fail(e, 1, "the temperature must be >= 1000 K, got " + e.Arg(1));
      c = BlackBodyChromaticity(kelvin);
    } else {
      ExpectArgs(e, 4, SIZE_MAX, "cspec l_min l_max v1 v2 ...");
      const double lo = Number(e, 1), hi = Number(e, 2);
      if (!(lo > 0 && hi > lo)) Fail(e, 2, "needs 0 < l_min < l_max (nm)");
      std::vector<double> values;
      for (size_t k = 3; k <= e.argc(); ++k) {
        values.push_back(Number(e, k));
        if (values.back() < 0) Fail(e, k, "spectral values must be >= 0, got " + e.Arg(k));
      }
      c = SpectrumChromaticity(lo, hi, values);
    }
    if (!c) {
      builder_.Warn(e.At(0), "colour",
                    std::string(e.keyword()) + ": no energy in 380-780 nm; the colour is left as it was");
      return;
    }
    *colour_ = *c;
  }

  void ColourMix(const Entity& e) {
    if (e.argc() < 2 || e.argc() % 2 != 0) {
      Fail(e, 0,
           "wrong number of arguments: got " + std::to_string(e.argc()) +
               ", expected 'cmix w1 c1 w2 c2 ...'");
    }
    std::vector<double> weights;
    std::vector<Chromaticity> colours;
    for (size_t k = 1; k <= e.argc(); k += 2) {
      weights.push_back(Number(e, k));
      const auto it = colours_.find(e.Arg(k + 1));
      if (it == colours_.end()) Fail(e, k + 1, "undefined colour '" + e.Arg(k + 1) + "'");
      colours.push_back(it->second);
    }
    const auto c = Mix(weights, colours);
    if (!c) Fail(e, 1, "the weights must sum to more than 0");
    *colour_ = *c;
  }

  void MaterialContext(const Entity& e) {
    material_ = SelectContext(e, materials_, unnamed_material_, "material");
    if (e.argc() == 1) return;  // selected, not changed
    material_->name = e.argc() == 0 ? "" : e.Arg(1);
    material_->defined = e.At(e.argc() == 0 ? 0 : 1);
    material_->version = ++clock_;
  }

  void Diffuse(const Entity& e) {
    ExpectArgs(e, 1, 1, std::string(e.keyword()) + " value");
    const double value = Number(e, 1);
    if (e.keyword() == "rd") {
      material_->rd = value;
      material_->rd_colour = *colour_;
      material_->rd_at = e.At(1);
    } else {
      material_->ed = value;
      material_->ed_colour = *colour_;
      material_->ed_at = e.At(1);
    }
    material_->version = ++clock_;
  }

  void IgnoredMaterial(const Entity& e) {
    if (e.keyword() == "sides") {
      ExpectArgs(e, 1, 1, "sides {1|2}");
      const auto n = ParseInt(e.words[1].text);
      if (!n || (*n != 1 && *n != 2)) Fail(e, 1, "must be 1 or 2, got '" + e.Arg(1) + "'");
      return;
    }
    if (e.keyword() == "td") {
      ExpectArgs(e, 1, 1, "td value");
    } else if (e.keyword() == "ir") {
      ExpectArgs(e, 2, 2, "ir n_real n_imag");
    } else {
      ExpectArgs(e, 2, 2, std::string(e.keyword()) + " value roughness");
    }
    for (size_t k = 1; k <= e.argc(); ++k) Number(e, k);
  }

  void VertexContext(const Entity& e) {
    vertex_ = SelectContext(e, vertices_, unnamed_vertex_, "vertex");
  }

  void VertexValue(const Entity& e) {
    const bool point = e.keyword() == "p";
    ExpectArgs(e, 3, 3, point ? "p x y z" : "n dx dy dz");
    (point ? vertex_->p : vertex_->n) = Point(e, 1);
  }

  const MgfVertex& VertexArg(const Entity& e, size_t k) const {
    const auto it = vertices_.find(e.Arg(k));
    if (it == vertices_.end()) Fail(e, k, "undefined vertex '" + e.Arg(k) + "'");
    return it->second;
  }

  // --- Geometry ----------------------------------------------------------------------

  // Fails at once if `pieces` more polygons, in every copy, would pass the surface limit.
  void Budget(const Entity& e, size_t pieces) const {
    if (surface_count_ + pieces * Copies().size() <= limits_.max_surfaces) return;
    Fail(e, 0, "would make more than " + std::to_string(limits_.max_surfaces) + " surfaces");
  }

  // f: the vertices in order, seams (a vertex named twice) cutting holes.
  void Face(const Entity& e) {
    ExpectArgs(e, 3, SIZE_MAX, "f v1 v2 v3 ...");
    Budget(e, 1);
    std::vector<Vec3> contour;
    for (size_t k = 1; k <= e.argc(); ++k) contour.push_back(VertexArg(e, k).p);
    Emit(e, {contour}, /*vertex_words=*/true);
  }

  // fh: the outer contour, then each hole after a "-".
  void FaceWithHoles(const Entity& e) {
    ExpectArgs(e, 3, SIZE_MAX, "fh v1 v2 v3 ... [- v1 v2 v3 ...]");
    Budget(e, 1);
    std::vector<std::vector<Vec3>> contours(1);
    for (size_t k = 1; k <= e.argc(); ++k) {
      if (e.words[k].text == "-") {
        if (contours.back().size() < 3) Fail(e, k, "a contour needs at least 3 vertices");
        contours.emplace_back();
        continue;
      }
      contours.back().push_back(VertexArg(e, k).p);
    }
    if (contours.back().size() < 3) Fail(e, e.argc(), "a contour needs at least 3 vertices");
    Emit(e, contours, /*vertex_words=*/false);
  }

  void Sphere(const Entity& e) {
    ExpectArgs(e, 2, 2, "sph vc radius");
    const Vec3 c = VertexArg(e, 1).p;
    const double r = Number(e, 2);
    if (r == 0) Fail(e, 2, "the radius must not be zero");
    EmitAll(e, MgfSphere(c, r));
  }

  void Cylinder(const Entity& e) {
    ExpectArgs(e, 3, 3, "cyl v1 radius v2");
    const double r = Number(e, 2);
    Cone(e, VertexArg(e, 1).p, r, VertexArg(e, 3).p, r);
  }

  void Cone(const Entity& e) {
    ExpectArgs(e, 4, 4, "cone v1 rad1 v2 rad2");
    Cone(e, VertexArg(e, 1).p, Number(e, 2), VertexArg(e, 3).p, Number(e, 4));
  }

  void Cone(const Entity& e, const Vec3& p1, double r1, const Vec3& p2, double r2) {
    if (r1 == 0 && r2 == 0) Fail(e, 2, "the radii must not both be zero");
    if ((r1 < 0 && r2 > 0) || (r1 > 0 && r2 < 0)) Fail(e, 2, "the radii must have the same sign");
    if (!(Length(p1 - p2) > 0)) Fail(e, 1, "the axis has zero length (its ends coincide)");
    EmitAll(e, MgfCone(p1, r1, p2, r2));
  }

  // ring and torus: about a vertex whose normal gives the axis.
  const MgfVertex& AxisVertex(const Entity& e) {
    const MgfVertex& c = VertexArg(e, 1);
    if (!(LengthSquared(c.n) > 0)) {
      Fail(e, 1, "vertex '" + e.Arg(1) + "' has no normal (n), which gives the " +
                     std::string(e.keyword()) + " its axis");
    }
    return c;
  }

  void Ring(const Entity& e) {
    ExpectArgs(e, 3, 3, "ring vc rmin rmax");
    const MgfVertex& c = AxisVertex(e);
    const double rmin = Number(e, 2), rmax = Number(e, 3);
    if (rmin < 0) Fail(e, 2, "the inner radius must be >= 0, got " + FormatNumber(rmin));
    if (!(rmax > rmin)) Fail(e, 3, "the outer radius must exceed the inner one");
    EmitAll(e, MgfRing(c.p, c.n, rmin, rmax));
  }

  void Torus(const Entity& e) {
    ExpectArgs(e, 3, 3, "torus vc rmin rmax");
    const MgfVertex& c = AxisVertex(e);
    const double rmin = Number(e, 2), rmax = Number(e, 3);
    // The minimum radius may be zero (the specification): the tube then meets the axis.
    if (rmax == 0 || (rmin != 0 && (rmin < 0) != (rmax < 0))) {
      Fail(e, 2, "the radii must have the same sign, and the outer one must not be zero");
    }
    if (!(std::fabs(rmax) > std::fabs(rmin))) Fail(e, 3, "the outer radius must exceed the inner one");
    EmitAll(e, MgfTorus(c.p, c.n, rmin, rmax));
  }

  void Prism(const Entity& e) {
    ExpectArgs(e, 4, SIZE_MAX, "prism v1 v2 v3 ... length");
    const double length = Number(e, e.argc());
    if (length == 0) Fail(e, e.argc(), "the length must not be zero");
    std::vector<Vec3> base;
    for (size_t k = 1; k < e.argc(); ++k) base.push_back(VertexArg(e, k).p);
    const Vec3 normal = NewellNormal(base);
    if (!(Length(normal) > 0)) Fail(e, 1, "the base polygon has zero area");
    EmitAll(e, MgfPrism(base, Normalize(normal), length));
  }

  void EmitAll(const Entity& e, const Polygons& polygons) {
    Budget(e, polygons.size());
    for (const auto& polygon : polygons) Emit(e, {polygon}, false);
  }

  // Adds the face `contours` (before the transforms; holes after the first) once per copy
  // the transforms make, flipped back where a copy is mirrored so it faces the mirror image
  // of its front. A face the builder would refuse is repaired (scenes/face_repair.h), with a
  // warning, or dropped when it has no area.
  void Emit(const Entity& e, const std::vector<std::vector<Vec3>>& contours, bool vertex_words) {
    for (const Affine& xf : Copies()) {
      const bool flip = xf.Det() < 0;
      std::vector<std::vector<Vec3>> placed;
      for (const auto& contour : contours) {
        const int n = static_cast<int>(contour.size());
        std::vector<Vec3> vertices(n);
        for (int j = 0; j < n; ++j) vertices[j] = xf(contour[flip && j > 0 ? n - j : j]);
        placed.push_back(std::move(vertices));
      }
      const std::string name = UniqueName();
      const RepairedFace face = RepairFace(placed);
      if (face.repair == FaceRepair::kDegenerate) {
        builder_.Warn(e.At(0), "degenerate", "face '" + name + "' dropped: " + face.detail);
        continue;
      }
      if (placed.size() == 1 && face.triangles.empty() && duplicates_.Seen(face.vertices)) {
        builder_.Warn(e.At(0), "duplicate-face",
                      "face '" + name + "' dropped: the same vertices as an earlier face");
        continue;
      }
      const std::string material = MaterialFor(e, name);
      if (face.triangles.empty()) {
        const bool as_given = face.repair == FaceRepair::kNone && contours.size() == 1;
        const int n = static_cast<int>(contours[0].size());
        builder_.AddSurface(name, material, face.vertices, [&](std::string_view part, int j) {
          if (as_given && vertex_words && part == "vertices" && j >= 0 && j < n)
            return e.At(1 + (flip && j > 0 ? n - j : j));
          return e.At(0);
        });
      } else {
        builder_.AddTriangulatedSurface(name, material, face.vertices, face.triangles, e.At(0));
      }
      if (const char* kind = RepairWarningKind(face.repair)) {
        builder_.Warn(e.At(0), kind, "face '" + name + "': " + face.detail);
      }
      ++surface_count_;
    }
  }


  // "<objects>/<k>" for the next k not yet taken.
  std::string UniqueName() {
    const std::string& prefix = prefix_.empty() ? kNoObject : prefix_;
    int& k = next_number_[prefix];
    std::string name;
    do {
      name = prefix + "/" + std::to_string(k++);
    } while (!names_.insert(name).second);
    return name;
  }

  // The hrad material for the current material as it is now, added when first used.
  std::string MaterialFor(const Entity& e, const std::string& surface) {
    const MgfMaterial& m = *material_;
    if (const auto it = added_.find(m.version); it != added_.end()) return it->second;
    const std::string base = m.name.empty() ? "(unnamed)" : m.name;
    std::string name = base;
    for (int k = 2; builder_.HasMaterial(name); ++k) name = base + "#" + std::to_string(k);
    // Reflectance: rd >= 1 clamped below 1, and a colour whose RGB would leave [0, 1)
    // desaturated at the same luminance, each with a warning (mgflib clips to the gamut too).
    const std::string label = "material '" + name + "'";
    double rd = m.rd;
    if (rd >= 1) {
      builder_.Warn(m.rd_at, "reflectance-clamped",
                    label + ": rd " + FormatNumber(rd) + " clamped to " +
                        FormatNumber(kMaxReflectance) + " (reflectance must stay below 1)");
      rd = kMaxReflectance;
    }
    RgbClip rd_clip, ed_clip;
    const Rgb reflectance = ToRgb(m.rd_colour, rd, kMaxReflectance, &rd_clip);
    const Rgb emission = ToRgb(m.ed_colour, m.ed / kWhiteEfficacy, 0, &ed_clip);
    for (const auto& [clip, colour, what, at] :
         {std::tuple{rd_clip, m.rd_colour, "rd", m.rd_at}, std::tuple{ed_clip, m.ed_colour, "ed", m.ed_at}}) {
      if (!clip.desaturated) continue;
      builder_.Warn(at, "gamut",
                    label + ": " + what + " colour cxy " + FormatNumber(colour.x, 4) + " " +
                        FormatNumber(colour.y, 4) + " is outside what RGB " +
                        (std::string(what) == "rd" ? "reflectance below 1" : "emission") +
                        " can give; desaturated to " + FormatNumber(100 * clip.saturation, 3) +
                        " % of its saturation at the same luminance");
    }
    std::string failed;  // which value the builder rejected
    try {
      builder_.AddMaterial(name, reflectance, emission, [&](std::string_view part, int) {
        failed = part;
        if (part == "reflectance") return m.rd_at;
        if (part == "emission") return m.ed_at;
        return m.defined;
      });
    } catch (const SceneError& error) {
      // Reported at the surface, naming the MGF value it came from.
      const bool is_rd = failed == "reflectance";
      const Chromaticity& colour = is_rd ? m.rd_colour : m.ed_colour;
      std::string from = (is_rd ? "rd " : "ed ") + FormatNumber(is_rd ? m.rd : m.ed);
      if (!is_rd) from += " lm/m^2 / " + FormatNumber(kWhiteEfficacy) + " lm/W";
      if (!colour.Neutral())
        from += " in cxy " + FormatNumber(colour.x) + " " + FormatNumber(colour.y);
      throw SceneError(e.At(0), "surface '" + surface + "': " + error.message() + " (from " + from +
                                    " at " + error.loc().ToString() + ")");
    }
    added_.emplace(m.version, name);
    return name;
  }

  static constexpr const char* kNoObject = "face";

  SceneBuilder builder_;
  std::vector<std::string> objects_;
  std::string prefix_;  // objects_ joined by '/'
  struct Context {
    std::vector<Affine> copies;  // every copy, the enclosing transforms included
    SourceLoc at;
  };
  std::vector<Context> xf_;
  const std::vector<Affine> identity_{Affine{}};
  size_t xf_base_ = 0;  // xf_ entries from enclosing files, which this one may not end
  size_t copy_work_ = 0;
  int depth_ = 0;
  int includes_ = 0;

  std::unordered_map<std::string, MgfVertex> vertices_;
  std::unordered_map<std::string, Chromaticity> colours_;
  std::unordered_map<std::string, MgfMaterial> materials_;
  // The current contexts: a named one, or the unnamed one.
  MgfVertex unnamed_vertex_;
  MgfVertex* vertex_;
  Chromaticity unnamed_colour_;
  Chromaticity* colour_;
  MgfMaterial unnamed_material_;
  MgfMaterial* material_;
  long clock_ = 0;
  std::unordered_map<long, std::string> added_;  // material version -> hrad material

  std::unordered_map<std::string, int> next_number_;
  std::unordered_set<std::string> names_;
  size_t surface_count_ = 0;
  DuplicateFaces duplicates_;
  MgfLimits limits_;
};

}  // namespace

Scene LoadSceneMgf(const std::string& path, const MgfLimits& limits) {
  const std::string stem = fs::path(path).stem().string();
  return MgfReader(stem.empty() ? "scene" : stem, limits).Read(path);
}

Scene LoadSceneMgf(const std::string& path) { return LoadSceneMgf(path, MgfLimits{}); }

}  // namespace hrad
