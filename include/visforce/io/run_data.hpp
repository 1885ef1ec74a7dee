#pragma once
// What `visforce run` and `visforce certify` left in a run folder, read back for plots and reports:
// trajectory.csv, summary.json, camera.csv for a rendered camera, and certificate.json and the gamma
// maps when certify wrote them.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace visforce {

/// A CSV table with a header line, every cell kept as the text written (so a copy is exact) and as
/// a number (empty or unreadable cells are nullopt).
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> text;  ///< [row][column]
  /// The index of a column; throws std::invalid_argument naming the column if there is none.
  std::size_t column(const std::string& name) const;
  /// The index of a column, or nullopt when there is none.
  std::optional<std::size_t> find_column(const std::string& name) const;
  /// Cell as a finite number, or nullopt (empty, unreadable, NaN or infinite).
  std::optional<double> number(std::size_t row, std::size_t column) const;
  std::size_t rows() const { return text.size(); }
};

/// Reads a CSV file written by visforce (no quoting). Throws std::runtime_error naming the file when
/// it cannot be read, std::invalid_argument naming the file (and the line) when it is empty or a
/// line's cells do not match the header.
CsvTable read_csv(const std::filesystem::path& path);

/// Reads a JSON file. Throws std::runtime_error naming the file when it cannot be read,
/// std::invalid_argument naming the file when it is not JSON.
nlohmann::json read_json(const std::filesystem::path& path);

/// The columns of the observer's estimate in trajectory.csv (runs of the estimated loop).
struct EstimateColumns {
  std::size_t xo_hat, yo_hat;    ///< p̂_wo [m]
  std::size_t vxo_hat, vyo_hat;  ///< ṗ̂_wo [m/s]
};

/// The plant a run simulated: the analytic model, or MuJoCo when the folder says so.
enum class RunPlant { analytic, mujoco };

struct RunData {
  std::filesystem::path dir;
  std::string folder;              ///< the folder's name, e.g. paper_l2_gain_a_unknown
  std::string scenario;            ///< summary.json's scenario name
  bool urdf_arm = false;           ///< a URDF arm's run (arm.urdf): its columns are per joint
  bool spatial = false;            ///< a three-dimensional run (task: {space: spatial}, docs/three-d.md)
  std::string target_velocity;     ///< "known", "unknown" or "estimated" (the controller's loop)
  std::string image = "frame";     ///< controller.image: "frame", or "predicted" (estimated loop only)
  std::string camera_source = "model";  ///< camera.source: "model", or "rendered"
  RunPlant plant = RunPlant::analytic;
  nlohmann::json summary;
  std::optional<nlohmann::json> certificate;
  CsvTable trajectory;
  /// The estimate's columns when trajectory.csv has them (written by visforce since the observer).
  std::optional<EstimateColumns> estimate;
  /// camera.csv (io/output.hpp's kCameraCsvHeader) when the run had a rendered camera.
  std::optional<CsvTable> camera;

  const nlohmann::json& resolved() const { return summary.at("resolved_scenario"); }
  /// `DIR/gamma_map_<loop>.csv` if certify wrote it.
  std::optional<std::filesystem::path> gamma_map(const std::string& loop) const;
  /// "analytic model" or "MuJoCo".
  std::string plant_name() const;
};

/// Reads a run folder; throws std::invalid_argument naming the folder and the missing file, or the
/// file that is not as visforce wrote it: not CSV or JSON (read_csv, read_json), a summary.json
/// whose values are not of the types `run` writes, a trajectory.csv with some of the estimate's
/// four columns but not all, a camera.csv without one of kCameraCsvHeader's columns.
RunData load_run(const std::filesystem::path& dir);

}  // namespace visforce
