// Shards of a sweep and their merge into the unsharded sweep.csv and sweep.json.
#include <charconv>
#include <map>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include <nlohmann/json.hpp>

#include "sweep/text.hpp"
#include "visforce/io/output.hpp"
#include "visforce/sweep/sweep_run.hpp"

namespace visforce {
namespace fs = std::filesystem;
using sweep_detail::read_text;
using sweep_detail::row_index;

SweepShard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  SweepShard s;
  auto parse = [](std::string_view v, std::size_t& out) {
    const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
    return !v.empty() && ec == std::errc() && p == v.data() + v.size();
  };
  if (slash == std::string::npos || !parse(std::string_view(text).substr(0, slash), s.index) ||
      !parse(std::string_view(text).substr(slash + 1), s.count) || s.count < 1 || s.index < 1 || s.index > s.count) {
    throw std::invalid_argument("--shard " + text + ": must be I/N with 1 <= I <= N, e.g. 2/3");
  }
  return s;
}

void merge_sweeps(const std::vector<fs::path>& dirs, const fs::path& out) {
  if (dirs.empty()) throw std::invalid_argument("sweep-merge: give the folders of the shards");
  std::map<std::size_t, std::string> rows;
  std::map<std::size_t, fs::path> shards;
  nlohmann::ordered_json first;
  std::string header;
  for (const fs::path& dir : dirs) {
    nlohmann::ordered_json meta;
    try {
      meta = nlohmann::ordered_json::parse(read_text(dir / "sweep.json"));
    } catch (const std::exception& e) {
      throw std::invalid_argument(dir.string() + ": not a finished sweep (no readable sweep.json): " + e.what());
    }
    if (first.is_null()) first = meta;
    if (meta.value("identity", "") != first.value("identity", "") || meta["runs"] != first["runs"] ||
        meta["shard"][1] != first["shard"][1] || meta["columns"] != first["columns"]) {
      throw std::invalid_argument(dir.string() + ": a shard of another sweep than " + dirs.front().string());
    }
    const std::size_t index = meta["shard"][0].get<std::size_t>();
    if (!shards.emplace(index, dir).second) {
      throw std::invalid_argument(dir.string() + ": shard " + std::to_string(index) + " given twice (also " +
                                  shards[index].string() + ")");
    }
    const std::string csv = read_text(dir / "sweep.csv");
    const auto nl = csv.find('\n');
    if (nl == std::string::npos) throw std::invalid_argument((dir / "sweep.csv").string() + ": no header");
    const std::string h = csv.substr(0, nl + 1);
    if (header.empty()) header = h;
    if (h != header) throw std::invalid_argument((dir / "sweep.csv").string() + ": its columns differ");
    std::size_t pos = nl + 1, count = 0;
    while (pos < csv.size()) {
      const auto e = csv.find('\n', pos);
      if (e == std::string::npos) throw std::invalid_argument((dir / "sweep.csv").string() + ": a row is cut short");
      const std::string_view line(csv.data() + pos, e - pos);
      std::size_t run = 0;
      if (!row_index(line, run)) throw std::invalid_argument((dir / "sweep.csv").string() + ": a row has no index");
      if (!rows.emplace(run, std::string(line) + "\n").second) {
        throw std::invalid_argument((dir / "sweep.csv").string() + ": run " + std::to_string(run) + " appears twice");
      }
      ++count;
      pos = e + 1;
    }
    if (count != meta["rows"].get<std::size_t>()) {
      throw std::invalid_argument((dir / "sweep.csv").string() + ": does not match its sweep.json");
    }
  }
  const std::size_t n = first["shard"][1].get<std::size_t>(), runs = first["runs"].get<std::size_t>();
  for (std::size_t i = 1; i <= n; ++i) {
    if (!shards.count(i)) {
      throw std::invalid_argument("sweep-merge: shard " + std::to_string(i) + "/" + std::to_string(n) + " is missing");
    }
  }
  if (rows.size() != runs) {
    throw std::invalid_argument("sweep-merge: the shards hold " + std::to_string(rows.size()) + " of " +
                                std::to_string(runs) + " runs");
  }
  std::string csv = header;
  for (const auto& [index, row] : rows) csv += row;
  fs::create_directories(out);
  write_file_atomically(out / "sweep.csv", csv);
  nlohmann::ordered_json meta = first;
  meta["shard"] = {1, 1};
  meta["rows"] = rows.size();
  write_file_atomically(out / "sweep.json", meta.dump(2) + "\n");
}

}  // namespace visforce
