// OBJ + MTL. A line scan of our own reads every statement we use, strictly, and remembers
// where each face and material value came from; tinyobjloader parses the same text as the
// reference reader, and must find as many vertices and materials. The scan is needed because
// tinyobjloader accepts what hrad must reject (it drops short faces, reads "abc" as 0, takes
// out-of-range indices with a warning, gives no line numbers). The values are the scan's:
// tinyobjloader's are not correctly rounded (0.7 comes back one ulp off, 1.79e308 as inf),
// and messages should echo numbers as written.
#include "scenes/obj_loader.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "scenes/colour.h"
#include "scenes/face_repair.h"
#include "scenes/scene_text.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;

// Faces before any usemtl get a mid grey, as OBJ viewers commonly show them.
constexpr double kDefaultReflectance = 0.5;


// --- Text ------------------------------------------------------------------------------

// Lines as tinyobjloader splits them: "\n", "\r\n" and a lone "\r" each end one.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  bool Next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    size_t end = text_.find_first_of("\r\n", pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    pos_ = end + (text_.compare(end, 2, "\r\n") == 0 ? 2 : 1);
    ++number_;
    return true;
  }
  int number() const { return number_; }
  size_t line_start(std::string_view line) const { return line.data() - text_.data(); }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int number_ = 0;
};

struct Word {
  std::string_view text;
  int column = 0;  // 1-based
};

// As in tinyobjloader, so that both see the same statements.
bool IsBlank(char c) { return c == ' ' || c == '\t'; }

// The words of `line` up to one that starts with '#' (the rest is a comment).
void SplitWords(std::string_view line, std::vector<Word>& words) {
  words.clear();
  size_t i = 0;
  while (true) {
    while (i < line.size() && IsBlank(line[i])) ++i;
    if (i >= line.size() || line[i] == '#') return;
    const size_t start = i;
    while (i < line.size() && !IsBlank(line[i])) ++i;
    words.push_back({line.substr(start, i - start), static_cast<int>(start) + 1});
  }
}

// From word `first` to the last word, as written (names may hold spaces).
std::string Rest(std::string_view line, const std::vector<Word>& words, size_t first) {
  const Word& last = words.back();
  const size_t begin = words[first].column - 1;
  return std::string(line.substr(begin, last.column - 1 + last.text.size() - begin));
}

// A finite number, else SceneError at the word: `what` is "v", "material 'wood': Kd", ...
double FiniteNumber(const Word& w, const SourceLoc& loc, const std::string& what) {
  const auto x = ParseNumber(w.text);
  if (!x) throw SceneError(loc, what + ": '" + std::string(w.text) + "' is not a number");
  if (!std::isfinite(*x)) {
    throw SceneError(loc, what + ": '" + std::string(w.text) + "' is not a finite number");
  }
  return *x;
}

// --- MTL -------------------------------------------------------------------------------

// One material of an MTL library, and where each of its values was given.
struct MtlMaterial {
  std::string name;
  SourceLoc defined;             // the newmtl line
  SourceLoc kd_at[3], ke_at[3];  // each channel's number; the newmtl line if not given
  Rgb kd{0, 0, 0}, ke{0, 0, 0};
};

// Reads the Kd or Ke statement `w`, and where its numbers are. "Kd r" means r r r, as in
// the MTL spec (tinyobjloader reads r 0 0).
void ScanColour(const std::vector<Word>& w, const std::string& file, int line,
                const std::string& material, SourceLoc (&at)[3], Rgb& value) {
  const std::string what = "material '" + material + "': " + std::string(w[0].text);
  if (w.size() >= 2 && (w[1].text == "spectral" || w[1].text == "xyz")) {
    throw SceneError({file, line, w[1].column},
                     what + " " + std::string(w[1].text) + " is not supported (give r g b)");
  }
  if (w.size() != 2 && w.size() != 4) {
    throw SceneError({file, line, w[0].column},
                     what + " needs 1 or 3 numbers (r [g b]), got " + std::to_string(w.size() - 1));
  }
  for (size_t k = 1; k < w.size(); ++k) {
    at[k - 1] = {file, line, w[k].column};
    value[k - 1] = FiniteNumber(w[k], at[k - 1], what);
  }
  if (w.size() == 2) {
    at[1] = at[2] = at[0];
    value[1] = value[2] = value[0];
  }
}

// One library's materials, in file order.
std::vector<MtlMaterial> LoadMtl(const std::string& path, const std::string& what,
                                 const SourceLoc& loc) {
  const std::string text = ReadSceneText(path, what, loc);
  std::vector<MtlMaterial> out;
  Lines lines(text);
  std::string_view line;
  std::vector<Word> w;
  while (lines.Next(line)) {
    SplitWords(line, w);
    if (w.empty()) continue;
    const int n = lines.number();
    if (w[0].text == "newmtl") {
      if (w.size() < 2) throw SceneError({path, n, w[0].column}, "newmtl needs a material name");
      MtlMaterial m;
      m.name = Rest(line, w, 1);
      m.defined = {path, n, w[1].column};
      for (int c = 0; c < 3; ++c) m.kd_at[c] = m.ke_at[c] = m.defined;
      out.push_back(std::move(m));
    } else if ((w[0].text == "Kd" || w[0].text == "Ke") && !out.empty()) {
      const bool diffuse = w[0].text == "Kd";
      MtlMaterial& m = out.back();
      ScanColour(w, path, n, m.name, diffuse ? m.kd_at : m.ke_at, diffuse ? m.kd : m.ke);
    }
  }

  std::istringstream stream(text);
  std::map<std::string, int> by_name;
  std::vector<tinyobj::material_t> parsed;
  std::string warning, error;
  tinyobj::LoadMtl(&by_name, &parsed, &stream, &warning, &error);
  // It lists the materials in file order, and one unnamed if there is no newmtl.
  if (parsed.size() != std::max<size_t>(out.size(), 1)) {
    throw std::logic_error("tinyobjloader found " + std::to_string(parsed.size()) +
                           " materials in " + path + ", the line scan " +
                           std::to_string(out.size()));
  }
  return out;
}

// --- OBJ -------------------------------------------------------------------------------

// A face as the scan found it; its vertex references are in ObjReader::refs_.
struct Face {
  std::string name;
  int line = 0;
  int usemtl = -1;  // index into ObjReader::usemtls_, -1 before any usemtl
  size_t first = 0;
  int count = 0;
};

// A vertex reference of a face: the 0-based index (relative ones resolved), or the 1-based
// index as written when it lies past the vertices read so far (checked at the end).
struct VertexRef {
  int index = 0;
  int written = 0;
  int column = 0;
};

struct Usemtl {
  std::string name;
  SourceLoc at;
};

class ObjReader {
 public:
  explicit ObjReader(const std::string& path) : path_(path), builder_(SceneName(path)) {}

  Scene Read() {
    std::string text = ReadSceneText(path_, "scene file", {path_});
    Scan(text);
    CrossCheck(text);
    for (const Face& f : faces_) AddFace(f);
    return std::move(builder_).Build({path_});
  }

 private:
  static std::string SceneName(const std::string& path) {
    const std::string stem = fs::path(path).stem().string();
    return stem.empty() ? "scene" : stem;
  }

  SourceLoc At(int line, const Word& w) const { return {path_, line, w.column}; }

  // Checks every statement we use and notes faces, materials and names. Blanks inline
  // comments in `text`, which tinyobjloader would read as a bad face index.
  void Scan(std::string& text) {
    Lines lines(text);
    std::string_view line;
    std::vector<Word> w;
    std::string object, group;
    while (lines.Next(line)) {
      SplitWords(line, w);
      if (w.empty()) continue;
      const size_t end = (w.back().column - 1) + w.back().text.size();
      const size_t start = lines.line_start(line);
      for (size_t i = end; i < line.size(); ++i) text[start + i] = ' ';

      const int n = lines.number();
      const std::string_view key = w[0].text;
      if (key == "v") {
        ++vertex_count_;
        const std::string what = "vertex " + std::to_string(vertex_count_);
        if (w.size() < 4 || w.size() > 8) {
          throw SceneError(At(n, w[0]), what +
                                            ": v needs 3 coordinates x y z (and at most 4 "
                                            "more numbers), got " +
                                            std::to_string(w.size() - 1) + " numbers");
        }
        double x[3];
        for (size_t k = 1; k < w.size(); ++k) {
          const double value = FiniteNumber(w[k], At(n, w[k]), what);
          if (k <= 3) x[k - 1] = value;
        }
        positions_.push_back({x[0], x[1], x[2]});
      } else if (key == "f") {
        const std::string& prefix = !group.empty() ? group : !object.empty() ? object : "face";
        ScanFace(w, n, UniqueName(prefix));
      } else if (key == "o") {
        object = w.size() > 1 ? Rest(line, w, 1) : "";
        group.clear();
      } else if (key == "g") {
        group = w.size() > 1 ? Rest(line, w, 1) : "";
      } else if (key == "usemtl") {
        if (w.size() < 2) throw SceneError(At(n, w[0]), "usemtl needs a material name");
        usemtls_.push_back({Rest(line, w, 1), At(n, w[1])});
      } else if (key == "mtllib") {
        if (w.size() < 2) throw SceneError(At(n, w[0]), "mtllib needs a file name");
        // File names are separated by spaces; "\ " is a space within one.
        std::string name;
        for (size_t k = 1; k < w.size(); ++k) {
          name += w[k].text;
          if (name.back() == '\\' && k + 1 < w.size()) {
            name.back() = ' ';
            continue;
          }
          LoadLibrary(name, At(n, w[k]));
          name.clear();
        }
      } else if (key == "cstype" || key == "curv" || key == "curv2" || key == "surf") {
        throw SceneError(At(n, w[0]), "free-form geometry ('" + std::string(key) +
                                          "') is not supported; export polygons");
      }
      // Everything else (vt, vn, s, l, p, ...) adds no surfaces.
    }
  }

  // "<prefix>/<k>" for the next k not yet taken.
  std::string UniqueName(const std::string& prefix) {
    int& k = next_number_[prefix];
    std::string name;
    do {
      name = prefix + "/" + std::to_string(k++);
    } while (!names_.insert(name).second);
    return name;
  }

  void ScanFace(const std::vector<Word>& w, int line, std::string name) {
    Face f{std::move(name), line, static_cast<int>(usemtls_.size()) - 1, refs_.size(),
           static_cast<int>(w.size()) - 1};
    const std::string label = "surface '" + f.name + "': ";
    for (size_t k = 1; k < w.size(); ++k) {
      const std::string_view ref = w[k].text;
      const auto index = ParseInt(ref.substr(0, ref.find('/')));
      if (!index || !ValidTexNormalPart(ref)) {
        throw SceneError(At(line, w[k]), label + "'" + std::string(ref) +
                                             "' is not a vertex reference (v, v/vt, v//vn or "
                                             "v/vt/vn)");
      }
      if (*index == 0) {
        throw SceneError(At(line, w[k]), label + "vertex index 0 is invalid (OBJ counts from 1)");
      }
      VertexRef r{*index > 0 ? *index - 1 : vertex_count_ + *index, *index, w[k].column};
      if (r.index < 0) {
        throw SceneError(At(line, w[k]), label + "relative vertex index " + std::to_string(*index) +
                                             " is out of range: " + std::to_string(vertex_count_) +
                                             " vertices precede this face");
      }
      refs_.push_back(r);
    }
    faces_.push_back(std::move(f));
  }

  // After "v", either nothing or "/vt", "//vn", "/vt/vn" with non-zero integers.
  static bool ValidTexNormalPart(std::string_view ref) {
    const size_t slash = ref.find('/');
    if (slash == std::string_view::npos) return true;
    const std::string_view rest = ref.substr(slash + 1);
    const size_t slash2 = rest.find('/');
    const std::string_view vt = rest.substr(0, slash2);
    const auto nonzero = [](std::string_view s) {
      const auto i = ParseInt(s);
      return i && *i != 0;
    };
    if (slash2 == std::string_view::npos) return nonzero(vt);
    return (vt.empty() || nonzero(vt)) && nonzero(rest.substr(slash2 + 1));
  }

  void LoadLibrary(const std::string& name, const SourceLoc& at) {
    fs::path file(name);
    if (file.is_relative()) file = fs::path(path_).parent_path() / file;
    if (!libraries_.insert(file.string()).second) return;
    library_names_ += (library_names_.empty() ? "" : ", ") + name;
    for (MtlMaterial& m : LoadMtl(file.string(), "material library '" + name + "'", at)) {
      materials_.try_emplace(m.name, std::move(m));  // the first definition wins
    }
  }

  // tinyobjloader must find the same vertices.
  void CrossCheck(const std::string& text) {
    std::istringstream stream(text);
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> unused;
    std::string warning, error;
    // No material reader: the libraries are loaded by LoadLibrary, which knows the lines.
    if (!tinyobj::LoadObj(&attrib, &shapes, &unused, &warning, &error, &stream, nullptr,
                          /*triangulate=*/false, /*default_vcols_fallback=*/false)) {
      while (!error.empty() && std::isspace(static_cast<unsigned char>(error.back()))) {
        error.pop_back();
      }
      // Its messages end "... line 12.)": locate the error there.
      SourceLoc loc{path_};
      if (const size_t at = error.rfind("line "); at != std::string::npos) {
        loc.line = std::atoi(error.c_str() + at + 5);
      }
      throw SceneError(loc, "cannot read OBJ: " + error);
    }
    if (attrib.vertices.size() != 3 * static_cast<size_t>(vertex_count_)) {
      throw std::logic_error("tinyobjloader read " + std::to_string(attrib.vertices.size() / 3) +
                             " vertices from " + path_ + ", the line scan " +
                             std::to_string(vertex_count_));
    }
  }

  // The hrad material for faces before any usemtl, added when first needed.
  const std::string& DefaultMaterial() {
    if (default_material_.empty()) {
      default_material_ = materials_.count("default") ? "default (no usemtl)" : "default";
      const double r = kDefaultReflectance;
      builder_.AddMaterial(default_material_, {r, r, r}, {0, 0, 0}, SourceLoc{path_});
    }
    return default_material_;
  }

  // Adds the library material `use` names, when first used by `f`.
  void AddMaterialFor(const Usemtl& use, const Face& f) {
    if (builder_.HasMaterial(use.name)) return;
    const auto it = materials_.find(use.name);
    if (it == materials_.end()) {
      throw SceneError(
          use.at, "surface '" + f.name + "': unknown material '" + use.name + "' (" +
                      (library_names_.empty() ? std::string("no mtllib names a material library")
                                              : "not defined in " + library_names_) +
                      ")");
    }
    const MtlMaterial& m = it->second;
    Rgb kd = m.kd;
    for (int c = 0; c < 3; ++c) {
      if (kd[c] < 1) continue;
      builder_.Warn(m.kd_at[c], "reflectance-clamped",
                    "material '" + m.name + "': Kd " + FormatNumber(kd[c]) + " clamped to " +
                        FormatNumber(kMaxReflectance) + " (reflectance must stay below 1)");
      kd[c] = kMaxReflectance;
    }
    try {
      builder_.AddMaterial(m.name, kd, m.ke, [&m](std::string_view part, int c) {
        if (part == "reflectance" && c >= 0 && c < 3) return m.kd_at[c];
        if (part == "emission" && c >= 0 && c < 3) return m.ke_at[c];
        return m.defined;
      });
    } catch (const SceneError& e) {
      // Reported at the face: the surface is what the user looks for first.
      throw SceneError({path_, f.line}, "surface '" + f.name + "': " + e.message() + " (from " +
                                            e.loc().ToString() + ")");
    }
  }

  void AddFace(const Face& f) {
    std::vector<Vec3> vertices;
    vertices.reserve(f.count);
    for (int k = 0; k < f.count; ++k) {
      const VertexRef& r = refs_[f.first + k];
      if (r.index >= vertex_count_) {
        throw SceneError({path_, f.line, r.column},
                         "surface '" + f.name + "': vertex index " + std::to_string(r.written) +
                             " is out of range: the file has " + std::to_string(vertex_count_) +
                             " vertices");
      }
      vertices.push_back(positions_[r.index]);
    }
    const SourceLoc at{path_, f.line};
    if (f.count < 3) {  // not a face at all (OBJ writes lines with l)
      throw SceneError(at, "surface '" + f.name + "': a polygon needs at least 3 vertices, got " +
                               std::to_string(f.count));
    }
    const RepairedFace face = RepairFace(std::vector<std::vector<Vec3>>{vertices});
    if (face.repair == FaceRepair::kDegenerate) {
      builder_.Warn(at, "degenerate", "face '" + f.name + "' dropped: " + face.detail);
      return;
    }
    if (face.triangles.empty() && duplicates_.Seen(face.vertices)) {
      builder_.Warn(at, "duplicate-face",
                    "face '" + f.name + "' dropped: the same vertices as an earlier face");
      return;
    }
    const Usemtl* use = f.usemtl >= 0 ? &usemtls_[f.usemtl] : nullptr;
    if (use) AddMaterialFor(*use, f);
    const std::string& material = use ? use->name : DefaultMaterial();
    if (!face.triangles.empty()) {
      builder_.AddTriangulatedSurface(f.name, material, face.vertices, face.triangles, at);
    } else {
      const bool as_given = face.repair == FaceRepair::kNone;
      builder_.AddSurface(f.name, material, face.vertices,
                          [&](std::string_view part, int index) -> SourceLoc {
                            if (as_given && part == "vertices" && index >= 0 && index < f.count) {
                              return {path_, f.line, refs_[f.first + index].column};
                            }
                            if (part == "material" && use) return use->at;
                            return at;
                          });
    }
    if (const char* kind = RepairWarningKind(face.repair)) builder_.Warn(at, kind, "face '" + f.name + "': " + face.detail);
  }

  std::string path_;
  SceneBuilder builder_;
  int vertex_count_ = 0;
  std::vector<Vec3> positions_;
  std::vector<Face> faces_;
  std::vector<VertexRef> refs_;
  std::vector<Usemtl> usemtls_;
  std::unordered_map<std::string, int> next_number_;
  std::unordered_set<std::string> names_;
  std::unordered_set<std::string> libraries_;  // resolved paths already loaded
  std::string library_names_;                  // as written, for messages
  std::unordered_map<std::string, MtlMaterial> materials_;
  std::string default_material_;
  DuplicateFaces duplicates_;
};

}  // namespace

Scene LoadSceneObj(const std::string& path) { return ObjReader(path).Read(); }

}  // namespace hrad
