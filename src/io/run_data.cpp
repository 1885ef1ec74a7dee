#include "visforce/io/run_data.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "visforce/io/file_error.hpp"
#include "visforce/io/output.hpp"

namespace visforce {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream is(line);
  while (std::getline(is, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("read", path, errno);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  throw std::invalid_argument("no column " + name);
}

std::optional<std::size_t> CsvTable::find_column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  return std::nullopt;
}

std::optional<double> CsvTable::number(std::size_t row, std::size_t column) const {
  if (row >= text.size() || column >= text[row].size()) return std::nullopt;
  const std::string& s = text[row][column];
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

CsvTable read_csv(const std::filesystem::path& path) {
  std::istringstream in(slurp(path));
  CsvTable t;
  std::string line;
  if (!std::getline(in, line)) throw std::invalid_argument(path.string() + ": empty");
  t.header = split(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    t.text.push_back(split(line));
    if (t.text.back().size() != t.header.size()) {
      throw std::invalid_argument(path.string() + ": line " + std::to_string(t.text.size() + 1) + " has " +
                               std::to_string(t.text.back().size()) + " cells, the header " +
                               std::to_string(t.header.size()));
    }
  }
  return t;
}

nlohmann::json read_json(const std::filesystem::path& path) {
  try {
    return nlohmann::json::parse(slurp(path));
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(path.string() + ": " + e.what());
  }
}

std::optional<std::filesystem::path> RunData::gamma_map(const std::string& loop) const {
  const std::filesystem::path p = dir / ("gamma_map_" + loop + ".csv");
  if (std::filesystem::exists(p)) return p;
  return std::nullopt;
}

namespace {

// The four columns of kObserverTrajectoryColumns, all or none.
std::optional<EstimateColumns> estimate_columns(const CsvTable& t, const std::filesystem::path& path) {
  const char* names[] = {"xo_hat", "yo_hat", "vxo_hat", "vyo_hat"};
  std::optional<std::size_t> found[4];
  int n = 0;
  for (int i = 0; i < 4; ++i) n += (found[i] = t.find_column(names[i])).has_value();
  if (n == 0) return std::nullopt;
  if (n < 4) {
    std::string missing;
    for (int i = 0; i < 4; ++i) {
      if (!found[i]) missing += std::string(missing.empty() ? "" : ", ") + names[i];
    }
    throw std::invalid_argument(path.string() + ": the estimate's columns are incomplete (no " + missing + ")");
  }
  return EstimateColumns{*found[0], *found[1], *found[2], *found[3]};
}

}  // namespace

std::string RunData::plant_name() const { return plant == RunPlant::mujoco ? "MuJoCo" : "analytic model"; }

RunData load_run(const std::filesystem::path& dir) {
  for (const char* f : {"summary.json", "trajectory.csv"}) {
    if (!std::filesystem::exists(dir / f)) {
      throw std::invalid_argument(dir.string() + ": no " + f + " (is it a folder written by visforce run?)");
    }
  }
  RunData r;
  r.dir = dir;
  r.folder = std::filesystem::absolute(dir).lexically_normal().filename().string();
  if (r.folder.empty()) r.folder = std::filesystem::absolute(dir).lexically_normal().parent_path().filename().string();
  r.summary = read_json(dir / "summary.json");
  std::string plant;
  // A summary.json of another shape (a value of the wrong type, a section missing) is bad input.
  try {
    r.scenario = r.summary.value("scenario", r.folder);
    r.urdf_arm = r.resolved().value("arm", nlohmann::json::object()).contains("urdf");
    r.spatial = r.resolved().contains("task");
    r.target_velocity = r.resolved().at("controller").value("target_velocity", "known");
    r.image = r.resolved().at("controller").value("image", "frame");
    r.camera_source = r.resolved().value("camera", nlohmann::json::object()).value("source", "model");
    // The plant: simulation.plant of the resolved scenario (or a top-level "plant"), else the folder's name.
    const auto& sim = r.resolved().value("simulation", nlohmann::json::object());
    if (sim.contains("plant") && sim["plant"].is_string()) plant = sim["plant"].get<std::string>();
    if (r.summary.contains("plant") && r.summary["plant"].is_string()) plant = r.summary["plant"].get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument((dir / "summary.json").string() + ": not as visforce run writes it: " + e.what());
  }
  const bool mujoco_folder = r.folder.size() >= 7 && r.folder.compare(r.folder.size() - 7, 7, "_mujoco") == 0;
  r.plant = (plant.find("mujoco") != std::string::npos || mujoco_folder) ? RunPlant::mujoco : RunPlant::analytic;
  if (std::filesystem::exists(dir / "certificate.json")) r.certificate = read_json(dir / "certificate.json");
  r.trajectory = read_csv(dir / "trajectory.csv");
  r.estimate = estimate_columns(r.trajectory, dir / "trajectory.csv");
  if (std::filesystem::exists(dir / "camera.csv")) {
    r.camera = read_csv(dir / "camera.csv");
    std::istringstream columns(kCameraCsvHeader);
    std::string c;
    while (std::getline(columns, c, ',')) {
      if (!r.camera->find_column(c)) throw std::invalid_argument((dir / "camera.csv").string() + ": no column " + c);
    }
  }
  return r;
}

}  // namespace visforce
