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
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "scenes/polygon.h"
#include "scenes/scene_text.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
// ed is luminous (lm/m^2); hrad wants W/m^2. 179 lm/W is the efficacy of equal-energy white
// light over the visible band, the factor Radiance's mgf2rad uses for the same conversion,
// so MGF scenes come out as bright as the reference translator makes them.
constexpr double kWhiteEfficacy = 179.0;
// Bounds on what one file can make, so that a runaway xf array or include fails, not hangs.
constexpr size_t kMaxInstances = 100000;    // copies made by the xf stack in effect
constexpr size_t kMaxCopyWork = 100000000;  // transform copies computed, in all
constexpr size_t kMaxSurfaces = 5000000;    // surfaces in the scene
constexpr int kMaxIncludes = 100000;        // files read, in all

// --- Text ------------------------------------------------------------------------------

struct Word {
  std::string_view text;
  int line = 0;
  int column = 0;  // 1-based
};

// The file's entities, one per call: the words of a line and of those it continues (a
// backslash ending a line joins the next to it).
class EntityReader {
 public:
  explicit EntityReader(std::string_view text) : text_(text) {}

  bool Next(std::vector<Word>& words) {
    words.clear();
    while (pos_ < text_.size()) {
      size_t end = text_.find('\n', pos_);
      if (end == std::string_view::npos) end = text_.size();
      std::string_view line = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      const bool continued = !line.empty() && line.back() == '\\';
      if (continued) line.remove_suffix(1);
      for (size_t i = 0; i < line.size();) {
        if (std::isspace(static_cast<unsigned char>(line[i]))) {
          ++i;
          continue;
        }
        const size_t start = i;
        while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
        words.push_back({line.substr(start, i - start), line_, static_cast<int>(start) + 1});
      }
      if (!continued && !words.empty()) return true;
    }
    return !words.empty();
  }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int line_ = 0;
};

// --- Transforms ------------------------------------------------------------------------

// p -> m p + t.
struct Affine {
  std::array<std::array<double, 3>, 3> m{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  Vec3 t{0, 0, 0};

  Vec3 Linear(const Vec3& p) const {
    return {m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z,
            m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z,
            m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z};
  }
  Vec3 operator()(const Vec3& p) const { return Linear(p) + t; }
  double Det() const {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  }
};

// `first`, then `second`.
Affine Then(const Affine& first, const Affine& second) {
  Affine r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      r.m[i][j] = second.m[i][0] * first.m[0][j] + second.m[i][1] * first.m[1][j] +
                  second.m[i][2] * first.m[2][j];
    }
  }
  r.t = second(first.t);
  return r;
}

// `a` applied n times.
Affine Power(Affine a, long n) {
  Affine r;
  for (; n > 0; n >>= 1, a = Then(a, a)) {
    if (n & 1) r = Then(r, a);
  }
  return r;
}

// Counter-clockwise about `axis` (0, 1, 2: x, y, z) seen from its tip; exact for multiples
// of 90 degrees, so that rotated boxes stay axis-aligned.
Affine Rotation(int axis, double degrees) {
  double c = std::cos(degrees * kPi / 180), s = std::sin(degrees * kPi / 180);
  const double quarters = degrees / 90;
  if (quarters == std::round(quarters) && std::fabs(quarters) < 1e9) {
    const int q = ((static_cast<long>(quarters) % 4) + 4) % 4;
    c = (q == 0) - (q == 2);
    s = (q == 1) - (q == 3);
  }
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  Affine r;
  r.m[i][i] = c;
  r.m[i][j] = -s;
  r.m[j][i] = s;
  r.m[j][j] = c;
  return r;
}

// --- Colour ----------------------------------------------------------------------------

// A CIE 1931 (x, y) chromaticity; the default is MGF's neutral, equal-energy white.
struct Colour {
  double x = 1.0 / 3, y = 1.0 / 3;
  bool Neutral() const { return x == 1.0 / 3 && y == 1.0 / 3; }
};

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

// Linear RGB on the sRGB (ITU-R BT.709) primaries, but with MGF's equal-energy white in
// place of sRGB's D65, so that an uncoloured MGF material comes out grey, not pink.
struct RgbSpace {
  Mat3 to_xyz, from_xyz;
};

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
    // Scale each primary so that r = g = b = 1 is the white, XYZ = (1, 1, 1).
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

// Luminance `Y` in `colour` as RGB whose luminance is exactly Y: a colour outside the gamut
// loses its negative channels and is scaled back to Y.
Rgb ToRgb(const Colour& colour, double Y) {
  if (colour.Neutral() || !(Y > 0)) return {Y, Y, Y};  // a bad value stays visible as it is
  const RgbSpace& s = Space();
  const double xyz[3] = {colour.x / colour.y * Y, Y, (1 - colour.x - colour.y) / colour.y * Y};
  Rgb rgb;
  for (int c = 0; c < 3; ++c) {
    rgb[c] = std::fmax(
        0.0, s.from_xyz[c][0] * xyz[0] + s.from_xyz[c][1] * xyz[1] + s.from_xyz[c][2] * xyz[2]);
  }
  const double luminance =
      s.to_xyz[1][0] * rgb[0] + s.to_xyz[1][1] * rgb[1] + s.to_xyz[1][2] * rgb[2];
  if (luminance > 0) {
    for (double& v : rgb) v *= Y / luminance;
  }
  return rgb;
}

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
  Colour rd_colour, ed_colour;
  SourceLoc defined, rd_at, ed_at;
  long version = 0;  // new with every change: a surface takes the values of its time
};

// An entity being read: its words (the keyword first) and its file.
struct Entity {
  const std::vector<Word>& words;
  const std::string& file;

  std::string_view keyword() const { return words[0].text; }
  size_t argc() const { return words.size() - 1; }
  std::string Arg(size_t k) const { return std::string(words[k].text); }
  SourceLoc At(size_t k) const { return {file, words[k].line, words[k].column}; }
};

[[noreturn]] void Fail(const Entity& e, size_t k, const std::string& message) {
  throw SceneError(e.At(k), std::string(e.keyword()) + ": " + message);
}

void ExpectArgs(const Entity& e, size_t min, size_t max, const std::string& usage) {
  if (e.argc() >= min && e.argc() <= max) return;
  Fail(e, 0,
       "wrong number of arguments: got " + std::to_string(e.argc()) + ", expected '" + usage + "'");
}

double Number(const Entity& e, size_t k) {
  const auto x = ParseNumber(e.words[k].text);
  if (!x) Fail(e, k, "'" + e.Arg(k) + "' is not a number");
  if (!std::isfinite(*x)) Fail(e, k, "'" + e.Arg(k) + "' is not a finite number");
  return *x;
}

Vec3 Point(const Entity& e, size_t first) {
  return {Number(e, first), Number(e, first + 1), Number(e, first + 2)};
}

// c, m and v: "c" alone selects the unnamed context, reset to its defaults; "c id" a defined
// one; "c id =" defines (or redefines) id from the defaults, "c id = template" from another.
template <typename T>
T* SelectContext(const Entity& e, std::unordered_map<std::string, T>& table, T& unnamed,
                 const char* kind) {
  if (e.argc() == 0) {
    unnamed = T{};
    return &unnamed;
  }
  const std::string id = e.Arg(1);
  if (e.argc() == 1) {
    const auto it = table.find(id);
    if (it == table.end()) Fail(e, 1, std::string("undefined ") + kind + " '" + id + "'");
    return &it->second;
  }
  if (e.argc() > 3 || e.words[2].text != "=") {
    ExpectArgs(e, 0, 0, std::string(e.keyword()) + " [id [= [template]]]");
  }
  T value{};
  if (e.argc() == 3) {
    const auto it = table.find(e.Arg(3));
    if (it == table.end()) Fail(e, 3, std::string("undefined ") + kind + " '" + e.Arg(3) + "'");
    value = it->second;
  }
  T& slot = table[id];
  slot = value;
  return &slot;
}

// Keeps vertex 0 and reverses the rest: the same polygon, facing the other way.
std::vector<Vec3> Reversed(std::vector<Vec3> polygon) {
  if (polygon.size() > 1) std::reverse(polygon.begin() + 1, polygon.end());
  return polygon;
}

// Two unit vectors completing w (unit) to a right-handed frame, as mgflib picks them.
void MakeAxes(const Vec3& w, Vec3& u, Vec3& v) {
  Vec3 e{0, 0, 0};
  if (std::fabs(w.x) < 0.6) {
    e.x = 1;
  } else if (std::fabs(w.y) < 0.6) {
    e.y = 1;
  } else {
    e.z = 1;
  }
  u = Normalize(Cross(e, w));
  v = Cross(w, u);
}

Vec3 CirclePoint(const Vec3& u, const Vec3& v, int k) {
  const double a = 2 * kPi * k / kMgfCircleSegments;
  return u * std::cos(a) + v * std::sin(a);
}

// --- Reader ----------------------------------------------------------------------------

class MgfReader {
 public:
  explicit MgfReader(const std::string& name) : builder_(name) {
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
        {"cspec", &MgfReader::IgnoredColour},
        {"cct", &MgfReader::IgnoredColour},
        {"cmix", &MgfReader::IgnoredColour},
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
    // Legal MGF that hrad cannot represent: an error rather than geometry silently lost.
    if (keyword == "torus" || keyword == "ies" || keyword == "fh") {
      const char* what = keyword == "torus" ? "tori"
                         : keyword == "ies" ? "IES luminaires"
                                            : "faces with holes (give them as 'f' with seams)";
      throw SceneError(e.At(0),
                       "'" + std::string(keyword) + "' is not supported: hrad reads no " + what);
    }
    throw SceneError(e.At(0), "unknown entity '" + std::string(keyword) + "'");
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
        if (copies.size() * array > kMaxInstances) Fail(e, 0, TooManyCopies());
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
    return "xf arrays make more than " + std::to_string(kMaxInstances) + " copies";
  }

  // Bounds the work of many transforms, each cheap, under a large array.
  void CountCopies(const SourceLoc& at, size_t n) {
    copy_work_ += n;
    if (copy_work_ > kMaxCopyWork) {
      throw SceneError(
          at, "xf: transforms make more than " + std::to_string(kMaxCopyWork) + " copies in all");
    }
  }

  // Enters a transform context: its copies, each placed by every copy of the one enclosing.
  void PushTransform(const std::vector<Affine>& local, const SourceLoc& at) {
    if (Copies().size() * local.size() > kMaxInstances) {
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

  // Spectral colours are not converted: the colour stays as it was (grey unless set by
  // cxy). Their numbers are still checked.
  void IgnoredColour(const Entity& e) {
    if (e.keyword() == "cct") {
      ExpectArgs(e, 1, 1, "cct temperature");
      Number(e, 1);
    } else if (e.keyword() == "cspec") {
      ExpectArgs(e, 3, SIZE_MAX, "cspec l_min l_max v1 v2 ...");
      for (size_t k = 1; k <= e.argc(); ++k) Number(e, k);
    } else {
      if (e.argc() < 2 || e.argc() % 2 != 0) {
        Fail(e, 0,
             "wrong number of arguments: got " + std::to_string(e.argc()) +
                 ", expected 'cmix w1 c1 w2 c2 ...'");
      }
      for (size_t k = 1; k <= e.argc(); k += 2) Number(e, k);
    }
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

  // Fails at once if `pieces` more polygons, in every copy, would pass kMaxSurfaces.
  void Budget(const Entity& e, size_t pieces) const {
    if (surface_count_ + pieces * Copies().size() <= kMaxSurfaces) return;
    Fail(e, 0, "would make more than " + std::to_string(kMaxSurfaces) + " surfaces");
  }

  void Face(const Entity& e) {
    Budget(e, 1);
    std::vector<Vec3> polygon;
    std::unordered_set<std::string_view> seen;
    for (size_t k = 1; k <= e.argc(); ++k) {
      polygon.push_back(VertexArg(e, k).p);
      // MGF cuts holes with seams, visiting vertices twice; hrad wants simple polygons.
      if (!seen.insert(e.words[k].text).second) {
        Fail(e, k,
             "vertex '" + e.Arg(k) +
                 "' appears twice: faces with holes (seams) are not "
                 "supported; split the face");
      }
    }
    Emit(e, polygon, /*vertex_words=*/true);
  }

  // Bands of latitude about the local z axis, each cut into segments; quadrilaterals, and
  // triangles at the poles. A negative radius turns the normals inward.
  void Sphere(const Entity& e) {
    ExpectArgs(e, 2, 2, "sph vc radius");
    const Vec3 c = VertexArg(e, 1).p;
    const double r = Number(e, 2);
    if (r == 0) Fail(e, 2, "the radius must not be zero");
    Budget(e, kMgfCircleSegments * kMgfSphereBands);
    const auto at = [&](int band, int k) {
      const double theta = kPi * band / kMgfSphereBands;
      if (band == 0 || band == kMgfSphereBands)
        return c + Vec3{0, 0, std::fabs(r) * std::cos(theta)};
      return c + (CirclePoint({1, 0, 0}, {0, 1, 0}, k) * std::sin(theta) +
                  Vec3{0, 0, std::cos(theta)}) *
                     std::fabs(r);
    };
    for (int band = 0; band < kMgfSphereBands; ++band) {
      for (int k = 0; k < kMgfCircleSegments; ++k) {
        std::vector<Vec3> polygon{at(band, k), at(band + 1, k)};
        if (band + 1 < kMgfSphereBands) polygon.push_back(at(band + 1, k + 1));
        if (band > 0) polygon.push_back(at(band, k + 1));
        Emit(e, r > 0 ? polygon : Reversed(polygon), false);
      }
    }
  }

  void Cylinder(const Entity& e) {
    ExpectArgs(e, 3, 3, "cyl v1 radius v2");
    const double r = Number(e, 2);
    MakeCone(e, VertexArg(e, 1).p, r, VertexArg(e, 3).p, r);
  }

  void Cone(const Entity& e) {
    ExpectArgs(e, 4, 4, "cone v1 rad1 v2 rad2");
    MakeCone(e, VertexArg(e, 1).p, Number(e, 2), VertexArg(e, 3).p, Number(e, 4));
  }

  // An open-ended truncated cone between circles about p1 and p2, normals outward for
  // positive radii and inward for negative ones (one radius may be zero: an apex).
  void MakeCone(const Entity& e, const Vec3& p1, double r1, const Vec3& p2, double r2) {
    if (r1 == 0 && r2 == 0) Fail(e, 2, "the radii must not both be zero");
    if ((r1 < 0 && r2 > 0) || (r1 > 0 && r2 < 0)) Fail(e, 2, "the radii must have the same sign");
    if (!(Length(p1 - p2) > 0)) Fail(e, 1, "the axis has zero length (its ends coincide)");
    Budget(e, kMgfCircleSegments);
    Vec3 u, v;
    const Vec3 w = Normalize(p1 - p2);
    MakeAxes(w, u, v);
    const bool inward = r1 < 0 || r2 < 0;
    r1 = std::fabs(r1);
    r2 = std::fabs(r2);
    for (int k = 0; k < kMgfCircleSegments; ++k) {
      const Vec3 d0 = CirclePoint(u, v, k), d1 = CirclePoint(u, v, k + 1);
      std::vector<Vec3> polygon;  // p1 side, p2 side, p2 side, p1 side, as in mgflib
      polygon.push_back(p1 + d0 * r1);
      polygon.push_back(p2 + d0 * r2);
      if (r2 > 0) polygon.push_back(p2 + d1 * r2);
      if (r1 > 0) polygon.push_back(p1 + d1 * r1);
      Emit(e, inward ? Reversed(polygon) : polygon, false);
    }
  }

  // A disc or annulus about vc, facing along vc's normal.
  void Ring(const Entity& e) {
    ExpectArgs(e, 3, 3, "ring vc rmin rmax");
    const MgfVertex& c = VertexArg(e, 1);
    const double rmin = Number(e, 2), rmax = Number(e, 3);
    if (!(LengthSquared(c.n) > 0)) {
      Fail(e, 1, "vertex '" + e.Arg(1) + "' has no normal (n), which gives the ring its facing");
    }
    if (rmin < 0) Fail(e, 2, "the inner radius must be >= 0, got " + FormatNumber(rmin));
    if (!(rmax > rmin)) Fail(e, 3, "the outer radius must exceed the inner one");
    Budget(e, kMgfCircleSegments);
    Vec3 u, v;
    MakeAxes(Normalize(c.n), u, v);
    for (int k = 0; k < kMgfCircleSegments; ++k) {
      const Vec3 d0 = CirclePoint(u, v, k), d1 = CirclePoint(u, v, k + 1);
      if (rmin == 0) {
        Emit(e, {c.p, c.p + d0 * rmax, c.p + d1 * rmax}, false);
      } else {
        Emit(e, {c.p + d0 * rmin, c.p + d0 * rmax, c.p + d1 * rmax, c.p + d1 * rmin}, false);
      }
    }
  }

  // The base polygon, a copy moved `length` against its normal, and the sides between:
  // a closed solid facing out (in, for a negative length).
  void Prism(const Entity& e) {
    ExpectArgs(e, 4, SIZE_MAX, "prism v1 v2 v3 ... length");
    const double length = Number(e, e.argc());
    if (length == 0) Fail(e, e.argc(), "the length must not be zero");
    Budget(e, e.argc() + 1);
    std::vector<Vec3> base;
    for (size_t k = 1; k < e.argc(); ++k) base.push_back(VertexArg(e, k).p);
    const Vec3 normal = NewellNormal(base);
    if (!(Length(normal) > 0)) Fail(e, 1, "the base polygon has zero area");
    const Vec3 shift = Normalize(normal) * length;
    std::vector<Vec3> top;
    for (const Vec3& p : base) top.push_back(p - shift);
    const size_t n = base.size();
    for (size_t i = 0; i < n; ++i) {
      const size_t prev = (i + n - 1) % n;
      Emit(e, {top[i], base[i], base[prev], top[prev]}, false);
    }
    Emit(e, {top.rbegin(), top.rend()}, false);
    Emit(e, base, false);
  }

  // Adds `polygon` (before the transforms) once per copy the transforms make, flipped
  // back where a copy is mirrored so it faces the mirror image of its front.
  void Emit(const Entity& e, const std::vector<Vec3>& polygon, bool vertex_words) {
    const int n = static_cast<int>(polygon.size());
    for (const Affine& xf : Copies()) {
      const bool flip = xf.Det() < 0;
      const auto given = [flip, n](int j) { return flip && j > 0 ? n - j : j; };
      std::vector<Vec3> vertices(n);
      for (int j = 0; j < n; ++j) vertices[j] = xf(polygon[given(j)]);
      const std::string name = UniqueName();
      const std::string material = MaterialFor(e, name);
      builder_.AddSurface(name, material, vertices, [&](std::string_view part, int j) {
        if (vertex_words && part == "vertices" && j >= 0 && j < n) return e.At(1 + given(j));
        return e.At(0);
      });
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
    std::string failed;  // which value the builder rejected
    try {
      builder_.AddMaterial(name, ToRgb(m.rd_colour, m.rd),
                           ToRgb(m.ed_colour, m.ed / kWhiteEfficacy),
                           [&](std::string_view part, int) {
                             failed = part;
                             if (part == "reflectance") return m.rd_at;
                             if (part == "emission") return m.ed_at;
                             return m.defined;
                           });
    } catch (const SceneError& error) {
      // Reported at the surface, naming the MGF value it came from.
      const bool rd = failed == "reflectance";
      const Colour& colour = rd ? m.rd_colour : m.ed_colour;
      std::string from = (rd ? "rd " : "ed ") + FormatNumber(rd ? m.rd : m.ed);
      if (!rd) from += " lm/m^2 / " + FormatNumber(kWhiteEfficacy) + " lm/W";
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
  std::unordered_map<std::string, Colour> colours_;
  std::unordered_map<std::string, MgfMaterial> materials_;
  // The current contexts: a named one, or the unnamed one.
  MgfVertex unnamed_vertex_;
  MgfVertex* vertex_;
  Colour unnamed_colour_;
  Colour* colour_;
  MgfMaterial unnamed_material_;
  MgfMaterial* material_;
  long clock_ = 0;
  std::unordered_map<long, std::string> added_;  // material version -> hrad material

  std::unordered_map<std::string, int> next_number_;
  std::unordered_set<std::string> names_;
  size_t surface_count_ = 0;
};

}  // namespace

Scene LoadSceneMgf(const std::string& path) {
  const std::string stem = fs::path(path).stem().string();
  return MgfReader(stem.empty() ? "scene" : stem).Read(path);
}

}  // namespace hrad
