#pragma once
// What `visforce view`'s page asks of the library, without HTTP: each request is a list of overrides
// (as `--set` takes them) on the scenario the viewer was started with, and each answer is what the
// command line would compute for that scenario: a run's columns and summary, the margins at the
// operating point, a certificate. The server (view_server.hpp) only moves these bytes.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <semaphore>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "visforce/sim/scenario.hpp"
#include "visforce/view/view_limits.hpp"

namespace visforce::view {

/// An answer: an HTTP status, its content type and its body.
struct Reply {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
};

/// The magic that opens a run's payload (run_payload); the format is docs/viewer.md's.
inline constexpr std::string_view kRunPayloadMagic = "VFVIEW01";

/// The viewer's API on one scenario file. Thread-safe: each call works on its own copy; at most
/// `max_concurrent_work` computations run at once, the others wait.
class ViewApi {
 public:
  /// Reads the scenario file (its `base:` chain resolved) with `overrides` (as `--set` gives them)
  /// and validates it. Throws ScenarioError (io/scenario_file.hpp) when it is not a valid planar
  /// scenario, std::invalid_argument for a three-dimensional scenario or a URDF arm, which the page
  /// does not draw yet.
  explicit ViewApi(const std::filesystem::path& scenario_file, const std::vector<std::string>& overrides = {},
                   ViewLimits limits = {});
  /// The same for a scenario already loaded (the Python package's visforce.view): requests override
  /// its dump (scenario_to_yaml). Throws std::invalid_argument for a URDF arm.
  explicit ViewApi(const Scenario& scenario, ViewLimits limits = {});

  /// GET /api/scenario: the scenario's name, its YAML (as --dump-scenario writes it), its tree,
  /// and the controls the page offers (controls()).
  Reply scenario() const;
  /// POST /api/validate: 200 with the resolved YAML, or 400 with the validator's problems.
  Reply validate(std::string_view body) const;
  /// POST /api/run: the run of the scenario with the request's overrides as run_payload's bytes,
  /// or 400 with the problems (bad JSON, a bad override, a limit). A request may carry its page's
  /// `session` (a string of at most 64 characters) and a `generation` (a whole number that grows
  /// with each of its requests): a run still waiting for a slot of work when a later generation of
  /// its session has arrived is not run, and gets 409, so that a slider's drag leaves no queue of
  /// stale runs behind it.
  Reply run(std::string_view body) const;
  /// POST /api/margins: ρ, the decay rate and the camera delay margin at the operating point
  /// (analysis/margins.hpp) of a scenario with `sensing`; `{"sampled": false}` without it.
  Reply margins(std::string_view body) const;
  /// POST /api/map: ρ over camera rate × latency (margins_map, analysis/margins.hpp) on the ranges
  /// of analysis.margins or their defaults, with the operating point: {rates, latencies, rho (by
  /// rate, then latency; null where a cell has no period), rate, latency}; `{"sampled": false}`
  /// without `sensing`.
  Reply map(std::string_view body) const;
  /// POST /api/frame: the eye-in-hand camera's image of the scene posed at {"q": [q1, q2],
  /// "p_wo": [x, y]} (a frame's pose from camera_frames), rendered by the vision layer's
  /// SceneRenderer as the rendered camera renders it: "VFFRAME1", width and height (uint32,
  /// little-endian), then width × height × 3 bytes of RGB, rows from the top. 503 when no GL
  /// context can be made or the build has no vision layer.
  Reply frame(std::string_view body) const;
  /// POST /api/certify: Theorem 2's certificate over analysis.region (analysis/certify.hpp), without
  /// the worst-case search, as certificate.json holds it.
  Reply certify(std::string_view body) const;
  /// The resolved scenario's YAML for the request's overrides (as --dump-scenario writes it), and
  /// its name; throws ScenarioError or std::invalid_argument as run() reports them.
  std::pair<std::string, std::string> resolved_yaml(std::string_view body) const;

  /// The resolved scenario's YAML (bases, the constructor's overrides and the defaults in): every
  /// request applies its overrides to it.
  const std::string& base_text() const { return base_; }
  const ViewLimits& limits() const { return limits_; }

 private:
  /// Whether a later generation of `session` than `generation` has arrived; registers this one.
  bool superseded(const std::string& session, std::uint64_t generation, bool register_it) const;

  std::string base_;
  ViewLimits limits_;
  mutable std::counting_semaphore<64> work_;
  mutable std::mutex latest_mutex_;
  mutable std::map<std::string, std::uint64_t> latest_;  ///< each session's latest generation
};

/// The controls the page shows for a resolved scenario tree (scenario_to_json): one per number a
/// user tunes (the gains, the wall's stiffness, the desired force, the target's motion, the rates,
/// latencies and noise of `sensing`, the observer's settings), each {key, label, unit, value, min,
/// max, step, scale ("linear" or "log")}, key an override path such as "controller.K_p[0]".
nlohmann::ordered_json controls(const nlohmann::ordered_json& tree);

/// A run's payload: kRunPayloadMagic, the header's length (uint32, little-endian), the header
/// (JSON: name, columns, rows, status, wall_ms, summary, yaml, and for a rendered camera
/// camera_frames: camera.csv's columns as lists) padded with spaces to a multiple of 8 bytes,
/// then `column_major`: the columns one after another, each of the header's `rows` little-endian
/// doubles, the values trajectory.csv reads back as.
std::string run_payload(const nlohmann::ordered_json& header, const std::vector<double>& column_major);

}  // namespace visforce::view
