#include "shard_merge.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <tuple>

#include "atomic_file.h"
#include "benchmark_plan.h"

namespace ocp::bench {
namespace {

std::string CaseOf(const ResultRow& r) {
  return r.at("task") + " T=" + r.at("horizon") + " " + r.at("solver") + " [" + r.at("variant") + "] repeat " +
         r.at("repeat");
}

// "K/N" as written by RunPlan; a malformed one is named.
std::pair<int, int> ParseShardField(const std::string& text, const std::string& where) {
  const size_t slash = text.find('/');
  try {
    size_t used_k = 0, used_n = 0;
    if (slash == std::string::npos) throw std::invalid_argument("");
    const int k = std::stoi(text.substr(0, slash), &used_k), n = std::stoi(text.substr(slash + 1), &used_n);
    if (used_k != slash || used_n != text.size() - slash - 1 || n < 1 || k < 0 || k >= n) throw std::invalid_argument("");
    return {k, n};
  } catch (const std::exception&) {
    throw PlanError(where + ": shard '" + text.substr(0, 40) + "' is not K/N");
  }
}

}  // namespace

std::vector<ResultRow> MergeResultTables(const std::vector<std::string>& inputs, const std::string& output,
                                         const MergeOptions& options) {
  struct Identity {
    std::string plan_hash;
    int k = 0, n = 1, rows = 0;
    bool operator<(const Identity& o) const { return std::tie(plan_hash, k, n) < std::tie(o.plan_hash, o.k, o.n); }
  };
  std::vector<ResultRow> rows;
  std::map<std::string, std::pair<size_t, std::string>> seen;  // case → (row, where)
  std::map<Identity, std::string> shard_file;                   // identity → the file holding it
  int replaced = 0;
  for (const std::string& path : inputs) {
    std::vector<int> lines;
    const auto part = ReadResultCsv(path, &lines);
    if (part.empty()) throw PlanError(path + ": holds no rows (a shard still running, or one killed before its first case?)");
    std::map<Identity, int> counts;
    for (size_t i = 0; i < part.size(); ++i) {
      const ResultRow& r = part[i];
      const std::string where = path + ":" + std::to_string(lines[i]);
      Identity id;
      id.plan_hash = r.at("plan_hash");
      std::tie(id.k, id.n) = ParseShardField(r.at("shard"), where);
      id.rows = std::stoi(r.at("shard_rows"));
      if (!options.expected_plan_hash.empty() && id.plan_hash != options.expected_plan_hash)
        throw PlanError(where + ": a row of plan " + id.plan_hash + ", not of this plan (" + options.expected_plan_hash +
                        "): a shard left from an earlier version of the plan?");
      const auto [it, first] = counts.emplace(id, 0);
      if (it->first.rows != id.rows) throw PlanError(where + ": shard_rows differs from the shard's other rows");
      ++it->second;
      const std::string key = r.at("task") + "|" + r.at("horizon") + "|" + r.at("integrator") + "|" + r.at("solver") +
                              "|" + r.at("variant") + "|" + r.at("repeat");
      const auto found = seen.find(key);
      if (found == seen.end()) {
        seen.emplace(key, std::make_pair(rows.size(), where));
        rows.push_back(r);
      } else if (options.replace_duplicates) {
        rows[found->second.first] = r;
        found->second.second = where;
        ++replaced;
      } else {
        throw PlanError("the case " + CaseOf(r) + " is in " + found->second.second + " and " + where +
                        " (--replace-duplicates keeps the later)");
      }
    }
    for (const auto& [id, count] : counts) {
      const std::string name = "plan " + id.plan_hash + " shard " + std::to_string(id.k) + "/" + std::to_string(id.n);
      if (count != id.rows)
        throw PlanError(path + ": " + name + " is partial: " + std::to_string(count) + " of its " +
                        std::to_string(id.rows) + " rows (interrupted? run it again with --resume)");
      const auto [other, fresh] = shard_file.emplace(id, path);
      if (!fresh && !options.replace_duplicates)
        throw PlanError(name + " is in " + other->second + " and in " + path);
    }
  }
  // Every shard set complete: N members of one plan hash.
  std::map<std::pair<std::string, int>, std::set<int>> sets;  // (hash, N) → K present
  for (const auto& [id, path] : shard_file) sets[{id.plan_hash, id.n}].insert(id.k);
  for (const auto& [set, present] : sets) {
    if (static_cast<int>(present.size()) == set.second) continue;
    std::string missing, files;
    for (int k = 0; k < set.second; ++k)
      if (!present.count(k)) missing += (missing.empty() ? "" : ",") + std::to_string(k);
    for (const auto& [id, path] : shard_file)
      if (id.plan_hash == set.first && id.n == set.second) files += (files.empty() ? "" : ", ") + path;
    throw PlanError("plan " + set.first + ": shard(s) " + missing + " of " + std::to_string(set.second) +
                    " missing (present: " + files + "); a shard from another run of an edited plan has another hash");
  }
  // A complete set reads as one unsharded run.
  std::map<std::string, int> set_rows;
  for (const auto& [id, path] : shard_file)
    if (id.n > 1) set_rows[id.plan_hash] += id.rows;
  for (ResultRow& r : rows) {
    const auto it = set_rows.find(r.at("plan_hash"));
    if (it == set_rows.end() || r.at("shard") == "0/1") continue;
    r.at("shard") = "0/1";
    r.at("shard_rows") = std::to_string(it->second);
  }
  if (replaced > 0) std::fprintf(stderr, "merge: %d duplicate rows replaced by later ones\n", replaced);
  FinalizeRows(rows);  // cost gaps across all shards, one sort order
  RequireRegularFile(output, "output");
  const std::string base = SummaryBase(output);
  CheckOutputPaths({output, base + "_summary.csv", base + "_summary.md"});
  WriteResultCsv(output, rows);
  WriteSummary(rows, base + "_summary.csv", base + "_summary.md");
  return rows;
}

size_t MergeDetailTables(const std::vector<std::string>& inputs, const std::string& output) {
  static const std::vector<std::string> kHeaders = {
      "task,horizon,integrator,solver,variant,iteration,time_s,cost,infeasibility,stationarity,step,regularization",
      "task,horizon,integrator,solver,variant,kind,stage,index,time,value,name"};
  using CaseKey = std::tuple<std::string, int, std::string, std::string, std::string>;
  std::map<CaseKey, std::pair<std::string, std::string>> blocks;  // case → (its lines, its file)
  std::string header;
  size_t data_rows = 0;
  for (const std::string& path : inputs) {
    std::ifstream in(path);
    if (!in) throw PlanError("cannot read '" + path + "'");
    std::string line;
    if (!std::getline(in, line)) throw PlanError(path + ":1: the file is empty (a shard still running, or killed?)");
    bool known = false;
    for (const std::string& h : kHeaders) known = known || line == h;
    if (!known) throw PlanError(path + ":1: not an ocpbench history or trajectory table");
    if (header.empty()) header = line;
    if (line != header) throw PlanError(path + ":1: a " + (line == kHeaders[0] ? "history" : "trajectory") +
                                        " table among tables of the other kind");
    const size_t columns = std::count(header.begin(), header.end(), ',') + 1;
    std::set<CaseKey> here;
    int number = 1;
    while (std::getline(in, line)) {
      ++number;
      if (line.empty()) continue;
      const std::vector<std::string> fields = SplitCsvLine(line);
      int horizon = 0;
      try {
        size_t used = 0;
        if (fields.size() != columns) throw std::invalid_argument("");
        horizon = std::stoi(fields[1], &used);
        if (used != fields[1].size()) throw std::invalid_argument("");
      } catch (const std::exception&) {
        throw PlanError(path + ":" + std::to_string(number) + ": not a row of this table (" +
                        std::to_string(fields.size()) + " fields, or a horizon that is not an integer)");
      }
      const CaseKey key{fields[0], horizon, fields[2], fields[3], fields[4]};
      auto [it, fresh] = blocks.emplace(key, std::make_pair(std::string(), path));
      if (!fresh && !here.count(key))
        throw PlanError("the case " + fields[0] + " T=" + fields[1] + " " + fields[3] + " [" + fields[4] + "] is in " +
                        it->second.second + " and " + path);
      here.insert(key);
      it->second.first += line + "\n";
      ++data_rows;
    }
  }
  RequireRegularFile(output, "output");
  CheckOutputPaths({output});
  AtomicFile file(output);
  file.stream() << header << "\n";
  for (const auto& [key, block] : blocks) file.stream() << block.first;
  file.Commit();
  return data_rows;
}

}  // namespace ocp::bench
