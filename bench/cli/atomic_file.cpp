#include "atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace ocp::bench {
namespace {

namespace fs = std::filesystem;

// A name for one of the process's open descriptors (/dev/stdout, /dev/fd/3, /proc/self/fd/1):
// even when it resolves to a regular file (stdout redirected to a file), replacing that file
// by a rename would cut off everything else the process writes there.
bool IsDescriptorAlias(const std::string& path) {
  for (const char* prefix : {"/dev/stdout", "/dev/stderr", "/dev/fd/", "/proc/"})
    if (path.rfind(prefix, 0) == 0) return true;
  return false;
}

// The file a path names once links are followed, one link at a time so that a chain through a
// descriptor alias stops there (the path itself if it is no link or cannot be resolved).
fs::path LinkTarget(const std::string& path) {
  fs::path current = path;
  for (int hop = 0; hop < 40; ++hop) {  // 40: the kernel's own limit on a chain of links
    std::error_code error;
    if (IsDescriptorAlias(current.string()) || !fs::is_symlink(fs::symlink_status(current, error))) return current;
    const fs::path next = fs::read_symlink(current, error);
    if (error) return current;
    current = next.is_absolute() ? next : (fs::absolute(current).parent_path() / next).lexically_normal();
  }
  return current;
}

// An existing path that is not a regular file (a device, a FIFO, a socket, a descriptor alias;
// a folder is reported by the callers).
bool IsSpecialFile(const fs::path& path) {
  if (IsDescriptorAlias(path.string())) return true;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  return !error && fs::exists(status) && !fs::is_regular_file(status) && !fs::is_directory(status);
}

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), target_(LinkTarget(path_).string()) {
  if (IsSpecialFile(target_)) {
    out_.open(target_, std::ios::out | std::ios::trunc);
    if (!out_) throw std::runtime_error("cannot write '" + path_ + "'");
    return;
  }
  temporary_ = target_ + ".partial-" + std::to_string(::getpid());
  out_.open(temporary_, std::ios::out | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write '" + path_ + "' (its temporary '" + temporary_ + "' cannot be created)");
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  if (!temporary_.empty()) std::remove(temporary_.c_str());
}

void AtomicFile::Commit() {
  out_.flush();
  const bool written = static_cast<bool>(out_);
  out_.close();
  committed_ = true;  // from here on, nothing is left for the destructor to remove
  if (!written || out_.fail()) {
    if (!temporary_.empty()) {
      std::remove(temporary_.c_str());
      throw std::runtime_error("error while writing '" + path_ + "' (disk full?); the file is unchanged");
    }
    throw std::runtime_error("error while writing '" + path_ + "' (disk full?); what it holds is incomplete");
  }
  if (temporary_.empty()) return;
  if (std::rename(temporary_.c_str(), target_.c_str()) != 0) {
    std::remove(temporary_.c_str());
    throw std::runtime_error("cannot replace '" + path_ + "' with the finished table");
  }
}

void CheckOutputPaths(const std::vector<std::string>& paths) {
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
    const fs::path folder = fs::absolute(p).parent_path();
    // create_directories says false, without an error, when another process made the folder
    // first (the shards of a Slurm array start together): only a folder that is still missing
    // is a failure.
    if (!fs::is_directory(folder, error)) {
      fs::create_directories(folder, error);
      std::error_code again;
      if (!fs::is_directory(folder, again))
        throw std::runtime_error("cannot create the folder '" + folder.string() + "' for output '" + p + "'" +
                                 (error ? ": " + error.message() : std::string()));
    }
    const fs::path target = LinkTarget(p);
    if (IsSpecialFile(target)) {  // opened only when written: opening a FIFO waits for its reader
      if (::access(target.c_str(), W_OK) != 0) throw std::runtime_error("cannot write '" + p + "'");
      continue;
    }
    AtomicFile probe(p);  // the folder takes a new file (the probe is removed, the path untouched)
  }
}

void RequireRegularFile(const std::string& path, const std::string& what) {
  const fs::path target = LinkTarget(path);
  if (IsSpecialFile(target))
    throw std::runtime_error(what + " '" + path + "' is not a regular file" +
                             (target.string() != path ? " (it links to '" + target.string() + "')" : std::string()) +
                             ": a result table is read back by --resume and merge, and its summaries are written "
                             "next to it; give a file path");
}

}  // namespace ocp::bench
