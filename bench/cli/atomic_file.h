// Result tables that survive faults: each is written under a temporary name in its own folder
// and renamed onto its path only when complete, so a reader (or `merge`) never sees a
// half-written table, and a killed run leaves the previous file in place. Every failure (open,
// write, flush, rename) throws std::runtime_error naming the path.
//
// A symbolic link is followed: the temporary goes next to the file it names and replaces that
// file, so the link stays a link. A path that exists and is not a regular file (a character
// device such as /dev/stdout or /dev/full, a FIFO) cannot be replaced by a rename — that would
// put a regular file in its place — so it is written directly, with the same checks.
#pragma once

#include <fstream>
#include <string>
#include <vector>

namespace ocp::bench {

class AtomicFile {
 public:
  // Opens "<target>.partial-<pid>" for writing, or the target itself if it is not a regular
  // file (throws if it cannot).
  explicit AtomicFile(std::string path);
  // Without Commit(), removes the temporary: the path keeps what it held.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  // Flushes, checks every write so far, closes and renames onto the path.
  void Commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_, target_, temporary_;  // temporary_ is empty when writing directly
  std::ofstream out_;
  bool committed_ = false;
};

// Throws std::runtime_error unless the non-empty paths name different files (as resolved on
// disk: "a.csv" and "./a.csv" are one) and each one's folder takes a new file (a missing folder
// is created, as `results/` on a fresh checkout or a cluster's scratch space). Called before
// the first solve, so that a bad output is found in a second, not after the run.
void CheckOutputPaths(const std::vector<std::string>& paths);

// Throws std::runtime_error unless the path is, or will be, a regular file (a link to one is
// fine). Result tables need that: --resume and merge read them back, and their summaries are
// written next to them ("/dev/stdout_summary.csv" is not a place for a file).
void RequireRegularFile(const std::string& path, const std::string& what);

}  // namespace ocp::bench
