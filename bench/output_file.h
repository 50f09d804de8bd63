// All-or-nothing output files: each is written to a temporary name beside its destination
// and renamed into place only when the whole command has succeeded.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace hrad {

class PendingOutputs {
 public:
  PendingOutputs() = default;
  ~PendingOutputs();  // removes whatever was not committed
  PendingOutputs(const PendingOutputs&) = delete;
  PendingOutputs& operator=(const PendingOutputs&) = delete;

  // Reserves `path` now (so an unwritable destination fails before any work is done) and
  // returns a handle for Write(). Throws std::runtime_error naming the path.
  int Reserve(const std::string& path);
  void Write(int handle, const std::string& bytes);
  // Writes through `write` (what is too large to build as a string first).
  void Write(int handle, const std::function<void(std::ostream&)>& write);
  // Renames every written file into place.
  void Commit();

 private:
  struct Entry {
    std::string path, temp;
    bool written = false;
  };
  std::vector<Entry> entries_;
  bool committed_ = false;
};

// One file written whole: a temporary name beside `path`, renamed into place (a reader never
// sees half of it). Throws std::runtime_error naming the path.
void WriteFileWhole(const std::string& path, const std::string& bytes);

}  // namespace hrad
