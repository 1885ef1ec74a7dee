#pragma once
// A small reproduction in a temporary folder, made by the `visforce` binary as `make reproduce`
// makes the real one: short runs of the paper's scenarios, a certificate without the worst-case
// search on a coarse region, the figures and the report. Shared by test_plot and test_report.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "report/child_process.hpp"
#include "text_files.hpp"

namespace visforce::testing {

using test::read_text;

/// Runs the CLI with `args` in `cwd`; returns its exit status.
inline int cli(const std::vector<std::string>& args, const std::filesystem::path& cwd) {
  return run_child_process(VISFORCE_CLI, args, cwd);
}

struct Reproduction {
  std::filesystem::path dir;  ///< holds the run folders, the figures and the report

  /// Builds it once per test executable.
  static const Reproduction& get() {
    static const Reproduction r = make();
    return r;
  }

 private:
  /// Every test runs in its own process (ctest), so the reproduction is made once per build of the
  /// binary and kept under the build folder, keyed by what it is made from; a process that finds it
  /// made reuses it. It is made in a temporary folder and renamed into place, so a half-made one is
  /// never seen.
  static Reproduction make() {
    namespace fs = std::filesystem;
    const fs::path root = fs::path(VISFORCE_CLI).parent_path() / "test-reproduction";
    std::string key;
    for (const fs::path& p : {fs::path(VISFORCE_CLI), fs::path(VISFORCE_SOURCE_DIR) / "scenarios/paper_stability.yaml",
                              fs::path(VISFORCE_SOURCE_DIR) / "scenarios/paper_l2_gain_a.yaml",
                              fs::path(VISFORCE_SOURCE_DIR) / "scenarios/camera_30hz.yaml",
                              fs::path(VISFORCE_SOURCE_DIR) / "docs/paper-notes.md"}) {
      key += std::to_string(fs::last_write_time(p).time_since_epoch().count()) + ":" + std::to_string(fs::file_size(p));
    }
    Reproduction r;
    r.dir = root / std::to_string(std::hash<std::string>{}(key));
    if (fs::exists(r.dir / "report.html")) return r;
    fs::create_directories(root);
    for (const auto& e : fs::directory_iterator(root)) {  // older binaries' reproductions
      if (e.path() != r.dir && e.path().filename().string().find(".tmp.") == std::string::npos) {
        std::error_code ec;
        fs::remove_all(e.path(), ec);
      }
    }
    const fs::path final_dir = r.dir;
    r.dir = root / (final_dir.filename().string() + ".tmp." + std::to_string(::getpid()));
    fs::remove_all(r.dir);
    fs::create_directories(r.dir);
    const std::string sc = std::string(VISFORCE_SOURCE_DIR) + "/scenarios/";
    // Short runs (1 s of paper_stability, 2.5 s of Gain A: the target moves for 2 s) keep the suite
    // fast under the sanitizers; the figures and the report do not depend on the duration.
    auto run = [&](const std::vector<std::string>& a) {
      const int s = cli(a, r.dir);
      if (s != 0) throw std::runtime_error("visforce exited with " + std::to_string(s));
    };
    run({"run", sc + "paper_stability.yaml", "--out", "paper_stability", "--set", "simulation.duration=1"});
    for (const char* loop : {"known", "unknown"}) {
      const std::string folder = std::string("paper_l2_gain_a") + (loop == std::string("known") ? "" : "_unknown");
      run({"run", sc + "paper_l2_gain_a.yaml", "--out", folder, "--set", "simulation.duration=2.5", "--set",
           std::string("controller.target_velocity=") + loop});
    }
    run({"certify", sc + "paper_l2_gain_a.yaml", "--out", "paper_l2_gain_a", "--no-worst-case", "--set",
         "simulation.duration=2.5", "--set", "analysis.region.n=[7,9]"});
    // On a real camera: Gain A at 30 Hz without latency and one frame late, both loops, into
    // sampled/; a 2 x 2 sweep over rate and latency (the 50 ms cell diverges) for the map.
    for (const char* loop : {"known", "unknown"}) {
      for (const char* latency : {"0", "0.033333333333333333"}) {
        const std::string folder = std::string("sampled/paper_l2_gain_a_30hz") +
                                   (latency == std::string("0") ? "" : "_1frame") +
                                   (loop == std::string("known") ? "" : "_unknown");
        const int s = cli({"run", sc + "paper_l2_gain_a.yaml", "--out", folder, "--set", "simulation.duration=2.5",
                           "--set", std::string("controller.target_velocity=") + loop, "--set",
                           "sensing.control_rate=1000", "--set", "sensing.camera.rate=30", "--set",
                           std::string("sensing.camera.latency=") + latency},
                          r.dir);
        if (s != 0 && s != 3) throw std::runtime_error("visforce exited with " + std::to_string(s));
      }
    }
    std::ofstream(r.dir / "camera.yaml") << "base: " << sc << "camera_30hz.yaml\n"
                                         << "grid:\n  simulation.duration: [2.5]\n"
                                         << "  sensing.camera.rate: [30, 60]\n  sensing.camera.latency: [0, 0.05]\n";
    // The diverged cell is a failed row: the sweep exits 4 with every row written.
    if (const int s = cli({"sweep", "camera.yaml", "--threads", "1", "--out", "camera_sweep"}, r.dir); s != 4) {
      throw std::runtime_error("visforce sweep exited with " + std::to_string(s) + ", not 4 (its diverged cell)");
    }
    run({"plot", "--out", ".", "--figures", "sampling_map", "camera_sweep", "paper_l2_gain_a"});
    // The margins of Gain A at 30 Hz on a small map, and the stability map with the sweep on it.
    run({"margins", sc + "camera_30hz.yaml", "--out", "margins/paper_l2_gain_a", "--set", "analysis.margins.n_rates=4",
         "--set", "analysis.margins.n_latencies=3"});
    run({"plot", "--out", ".", "--figures", "stability_map", "margins/paper_l2_gain_a", "camera_sweep"});
    // tune on camera_30hz (a coarse region keeps each evaluation cheap) and its trade-off figure.
    run({"tune", sc + "camera_30hz.yaml", "--out", "tune/camera_30hz_gamma", "--set", "analysis.region.n=[7,9]"});
    run({"plot", "--out", ".", "--figures", "tradeoff", "tune/camera_30hz_gamma"});
    run({"plot", "--out", ".", "--figures", "xi,s,passivity,torques,image_plane", "paper_stability"});
    run({"plot", "--out", ".", "--figures", "z,gamma_map", "paper_l2_gain_a", "paper_l2_gain_a_unknown"});
    run({"plot", "--out", ".", "--figures", "arm", "paper_stability", "paper_l2_gain_a"});
    fs::create_directories(r.dir / "report_data");
    std::ofstream(r.dir / "report_data" / "timings.tsv") << "run paper_stability\t0.25\ncertify paper_l2_gain_a\t1.5\n";
    run({"report", ".", "--paper-notes", std::string(VISFORCE_SOURCE_DIR) + "/docs/paper-notes.md"});
    std::error_code ec;
    fs::rename(r.dir, final_dir, ec);
    if (ec) fs::remove_all(r.dir, ec);  // another process made it first: use that one
    r.dir = final_dir;
    return r;
  }
};

/// Width and height of a PNG from its IHDR chunk; {0, 0} if the file is not a PNG.
inline std::pair<std::uint32_t, std::uint32_t> png_size(const std::string& bytes) {
  static const std::string signature("\x89PNG\r\n\x1a\n", 8);
  if (bytes.size() < 24 || bytes.compare(0, 8, signature) != 0 || bytes.compare(12, 4, "IHDR") != 0) return {0, 0};
  auto be32 = [&](std::size_t i) {
    return (std::uint32_t(std::uint8_t(bytes[i])) << 24) | (std::uint32_t(std::uint8_t(bytes[i + 1])) << 16) |
           (std::uint32_t(std::uint8_t(bytes[i + 2])) << 8) | std::uint32_t(std::uint8_t(bytes[i + 3]));
  };
  return {be32(16), be32(20)};
}

}  // namespace visforce::testing
