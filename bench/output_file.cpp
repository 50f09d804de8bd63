// Temporary-then-rename output files.
#include "bench/output_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace hrad {

PendingOutputs::~PendingOutputs() {
  for (const Entry& e : entries_)
    if (!committed_) std::remove(e.temp.c_str());
}

int PendingOutputs::Reserve(const std::string& path) {
  Entry e;
  e.path = path;
  e.temp = path + ".hrad-tmp-" + std::to_string(::getpid());
  std::ofstream probe(e.temp, std::ios::binary | std::ios::trunc);
  if (!probe) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  entries_.push_back(e);
  return static_cast<int>(entries_.size()) - 1;
}

void PendingOutputs::Write(int handle, const std::string& bytes) {
  Write(handle, [&](std::ostream& out) {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  });
}

void PendingOutputs::Write(int handle, const std::function<void(std::ostream&)>& write) {
  Entry& e = entries_.at(handle);
  std::ofstream out(e.temp, std::ios::binary | std::ios::trunc);
  write(out);
  out.close();
  if (!out) throw std::runtime_error("cannot write '" + e.path + "': " + std::strerror(errno));
  e.written = true;
}

void PendingOutputs::Commit() {
  for (const Entry& e : entries_) {
    if (!e.written) continue;
    if (std::rename(e.temp.c_str(), e.path.c_str()) != 0)
      throw std::runtime_error("cannot write '" + e.path + "': " + std::strerror(errno));
  }
  committed_ = true;
  for (const Entry& e : entries_)
    if (!e.written) std::remove(e.temp.c_str());
}

void WriteFileWhole(const std::string& path, const std::string& bytes) {
  PendingOutputs out;
  const int h = out.Reserve(path);
  out.Write(h, bytes);
  out.Commit();
}

}  // namespace hrad
