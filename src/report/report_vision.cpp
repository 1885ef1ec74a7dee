// The report's section "The rendered camera": the runs in DIR/vision/ (vision_30hz on the rendered
// camera and on the model camera), their table, the camera's GIF and the figure image_plane_camera.
#include <algorithm>

#include "report/report_doc.hpp"
#include "visforce/report/report.hpp"

namespace visforce::report_detail {

void vision_section(const std::filesystem::path& dir, std::vector<Block>& doc, Sources& src) {
  std::vector<RunData> runs;
  for (const auto& d : folders_with(dir / kVisionFolder, "summary.json")) runs.push_back(load_run(d));
  if (runs.empty()) return;
  // The model camera first: it is the reference the rendered one is held against.
  std::stable_sort(runs.begin(), runs.end(),
                   [](const RunData& a, const RunData& b) { return a.camera_source < b.camera_source; });
  doc.push_back({Block::heading, 2, "The rendered camera", {}, "", ""});
  doc.push_back({Block::paragraph, 0,
                 "With `camera.source: rendered` every frame of the sampled loop's camera is rendered by MuJoCo's "
                 "offscreen renderer from the end-effector, and the target is found in its pixels (a colour "
                 "threshold, the largest blob's centroid from its moments, undistorted with the assumed lens: "
                 "docs/vision.md); the frame then goes through the sensing pipeline as the model camera's image f "
                 "(4) does. A frame without the target, or whose blob touches the image border, is lost: the "
                 "controller keeps its last frame. The same scenario on the model camera is the reference.",
                 {}, "", ""});
  std::vector<std::vector<std::string>> rows = {{"run folder", "camera", "empirical L2 gain",
                                                 "final s = (F_ex [N], c_ey [px])", "frames lost / captured",
                                                 "lost to the detector (first at [s])",
                                                 "detection error ‖f − f_model‖ mean / max [px]", "status"}};
  for (const RunData& r : runs) {
    const std::string f = std::string(kVisionFolder) + "/" + r.folder + "/summary.json";
    const Json& s = r.summary;
    const std::string gain = src.number(s, f, "/empirical_l2_gain", 4);
    const std::string s1 = src.number(s, f, "/final/s/0", 3);
    const std::string s2 = src.number(s, f, "/final/s/1", 3);
    const std::string lost = src.number(s, f, "/sensing/frames_lost", 6);
    const std::string captured = src.number(s, f, "/sensing/frames_captured", 6);
    std::string target = "—", error = "—";
    if (r.camera_source == "rendered") {
      target = src.number(s, f, "/sensing/frames_target_lost", 6);
      const std::string first = src.number(s, f, "/sensing/first_target_lost", 4);
      if (first != "—") target += " (" + first + ")";
      const std::string mean = src.number(s, f, "/camera/detection/mean_error_px", 3);
      const std::string max = src.number(s, f, "/camera/detection/max_error_px", 3);
      error = mean + " / " + max;
    }
    rows.push_back({"`" + r.folder + "`", r.camera_source, gain, "(" + s1 + ", " + s2 + ")", lost + " / " + captured,
                    target, error, s.value("status", "?")});
  }
  doc.push_back({Block::table, 0, "", rows, "", ""});
  for (const RunData& r : runs) {
    const std::string gif = std::string(kVisionFolder) + "/" + r.folder + "/camera.gif";
    if (!std::filesystem::exists(dir / gif)) continue;
    const std::string mp4 = std::string(kVisionFolder) + "/" + r.folder + "/camera.mp4";
    doc.push_back({Block::figure, 0,
                   "What the camera of `" + r.folder + "` saw (every frame re-rendered from camera.csv's pose, at the "
                   "camera's rate): the cross is the detected centroid, the green ring the desired image point "
                   "f_d = Rᵀ(θ)(0, c_dy) and the green line c_y = c_dy through it; the frame time and, when it is, "
                   "“target lost” at the top left.",
                   {}, gif, std::filesystem::exists(dir / mp4) ? mp4 : ""});
  }
  const std::string figure = std::string(kVisionFolder) + "/image_plane_camera.png";
  if (std::filesystem::exists(dir / figure)) {
    const std::string svg = std::string(kVisionFolder) + "/image_plane_camera.svg";
    doc.push_back({Block::figure, 0,
                   "The detected image f (dots) against the model's f (4) at each frame's capture time (dashed), and "
                   "the distance between them; lost frames, when there are any, are crosses at the model's f.",
                   {}, figure, std::filesystem::exists(dir / svg) ? svg : ""});
  }
}

}  // namespace visforce::report_detail
