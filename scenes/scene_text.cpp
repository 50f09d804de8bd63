#include "scenes/scene_text.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace hrad {

namespace fs = std::filesystem;

std::string ReadSceneText(const std::string& path, const std::string& what, const SourceLoc& loc) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw SceneError(loc, "cannot open " + what + ": is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    throw SceneError(loc, "cannot open " + what + ": " +
                              (fs::exists(path, ec) ? std::strerror(error) : "no such file"));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw SceneError(loc, "cannot read " + what);
  std::string s = text.str();
  // Blank a UTF-8 byte-order mark, which would hide the first statement.
  if (s.rfind("\xEF\xBB\xBF", 0) == 0) s.replace(0, 3, "   ");
  // A NUL byte is no text (and C-string parsing would stop at it).
  if (const size_t nul = s.find('\0'); nul != std::string::npos) {
    const int line = 1 + static_cast<int>(std::count(s.begin(), s.begin() + nul, '\n'));
    throw SceneError({path, line}, "a NUL byte: not a text file");
  }
  return s;
}

}  // namespace hrad
