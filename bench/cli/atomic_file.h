// Result tables that survive faults: each is written under a temporary name in its own folder
// and renamed onto its path only when complete, so a reader (or `merge`) never sees a
// half-written table, and a killed run leaves the previous file in place. Every failure (open,
// write, flush, rename) throws std::runtime_error naming the path.
#pragma once

#include <fstream>
#include <string>
#include <vector>

namespace ocp::bench {

class AtomicFile {
 public:
  // Opens "<path>.partial-<pid>" for writing (throws if it cannot).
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
  std::string path_, temporary_;
  std::ofstream out_;
  bool committed_ = false;
};

// Throws std::runtime_error unless the non-empty paths name different files (as resolved on
// disk: "a.csv" and "./a.csv" are one) and each one's folder takes a new file. Called before
// the first solve, so that a bad output is found in a second, not after the run.
void CheckOutputPaths(const std::vector<std::string>& paths);

}  // namespace ocp::bench
