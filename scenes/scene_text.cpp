#include "scenes/scene_text.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace hrad {

namespace fs = std::filesystem;

std::string ReadSceneText(const std::string& path, const std::string& what, const SourceLoc& loc) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw SceneError(loc, "cannot open " + what + ": is a directory");
  // A device or a pipe (/dev/zero, a FIFO) could give endless text or none: only files.
  if (fs::exists(path, ec) && !fs::is_regular_file(path, ec)) {
    throw SceneError(loc, "cannot open " + what + ": not a regular file");
  }
  if (const auto size = fs::file_size(path, ec); !ec && size > kMaxSceneTextBytes) {
    throw SceneError(loc, "cannot open " + what + ": " + std::to_string(size >> 20) +
                              " MiB, more than the " + std::to_string(kMaxSceneTextBytes >> 20) +
                              " MiB a scene file may have");
  }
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

std::optional<double> ParseNumber(std::string_view text) {
  if (text.size() > 1 && text[0] == '+' && text[1] != '-') text.remove_prefix(1);
  double x = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, x);
  if (text.empty() || ptr != end) return std::nullopt;
  // Overflow or underflow: strtod gives the infinity or the tiny value.
  if (ec == std::errc::result_out_of_range) return std::strtod(std::string(text).c_str(), nullptr);
  if (ec != std::errc()) return std::nullopt;
  return x;
}

std::optional<int> ParseInt(std::string_view text) {
  int x = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, x);
  if (text.empty() || ptr != end || ec != std::errc()) return std::nullopt;
  return x;
}

}  // namespace hrad
