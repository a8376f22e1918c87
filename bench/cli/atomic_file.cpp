#include "atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace ocp::bench {

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)), temporary_(path_ + ".partial-" + std::to_string(::getpid())) {
  out_.open(temporary_, std::ios::out | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write '" + path_ + "' (its temporary '" + temporary_ + "' cannot be created)");
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  std::remove(temporary_.c_str());
}

void AtomicFile::Commit() {
  out_.flush();
  const bool written = static_cast<bool>(out_);
  out_.close();
  if (!written || out_.fail()) {
    std::remove(temporary_.c_str());
    committed_ = true;  // nothing left to remove
    throw std::runtime_error("error while writing '" + path_ + "' (disk full?); the file is unchanged");
  }
  if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    std::remove(temporary_.c_str());
    committed_ = true;
    throw std::runtime_error("cannot replace '" + path_ + "' with the finished table");
  }
  committed_ = true;
}

void CheckOutputPaths(const std::vector<std::string>& paths) {
  namespace fs = std::filesystem;
  std::vector<std::pair<fs::path, std::string>> seen;
  for (const std::string& p : paths) {
    if (p.empty()) continue;
    std::error_code error;
    const fs::path resolved = fs::weakly_canonical(fs::absolute(p), error);
    const fs::path key = error ? fs::absolute(p).lexically_normal() : resolved;
    for (const auto& [other, name] : seen)
      if (other == key) throw std::runtime_error("outputs '" + name + "' and '" + p + "' name the same file");
    seen.emplace_back(key, p);
    if (fs::is_directory(key, error)) throw std::runtime_error("output '" + p + "' is a directory");
    AtomicFile probe(p);  // the folder takes a new file (the probe is removed, the path untouched)
  }
}

}  // namespace ocp::bench
