// MGF's syntax: entities (a line and its continuations, split into located words) and
// the checked reading of their arguments, shared by the MGF reader's handlers.
#pragma once

#include <cctype>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "scenes/scene.h"

namespace hrad::mgf {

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

// An entity being read: its words (the keyword first) and its file.
struct Entity {
  const std::vector<Word>& words;
  const std::string& file;

  std::string_view keyword() const { return words[0].text; }
  size_t argc() const { return words.size() - 1; }
  std::string Arg(size_t k) const { return std::string(words[k].text); }
  SourceLoc At(size_t k) const { return {file, words[k].line, words[k].column}; }
};

[[noreturn]] void Fail(const Entity& e, size_t k, const std::string& message);

void ExpectArgs(const Entity& e, size_t min, size_t max, const std::string& usage);

double Number(const Entity& e, size_t k);

Vec3 Point(const Entity& e, size_t first);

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


}  // namespace hrad::mgf
