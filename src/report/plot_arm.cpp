// arm.gif and arm_strobe.png: the arm, the wall, the camera's footprint and the target.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "report/plot_detail.hpp"
#include "visforce/config.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/robot/robot_model.hpp"
#endif

namespace visforce::plot_detail {
namespace {

constexpr double kFramesPerSecond = 25.0;  // the animation runs in real time at this rate
constexpr int kStrobePoses = 12;           // poses of the strobe picture, equally spaced in path length
constexpr double kWallDepth = 0.15;        // [m] of wall drawn: deeper than the paper's 0.09 m penetration

/// One pose of the arm and what the camera sees, in the world frame [m].
struct Pose {
  double t = 0;
  std::vector<std::array<double, 2>> arm;  ///< base, the joints in between, the end-effector (the tool)
  double ee[2]{}, target[2]{};
  double footprint[5][2]{};
};

struct Geometry {
  double l1 = 0.3;
  double x0 = 0.3;            ///< the wall's rest surface
  double half_w = 0, half_h = 0;  ///< half the footprint [m]
  bool nominal_image = true;  ///< the scenario sets no image size: a 640 x 480 px footprint is drawn
#if VISFORCE_HAS_URDF
  std::optional<RobotModel> urdf;  ///< a URDF arm's run (arm.urdf): its links' origins from the model
#endif
  std::size_t joints = 2;          ///< q1..qn
};

#if VISFORCE_HAS_URDF
// The URDF arm the run names in its resolved scenario (the file must still be where it was).
RobotModel urdf_arm(const nlohmann::ordered_json& arm) {
  RobotDescription d;
  d.urdf = arm.at("urdf").get<std::string>();
  d.base = arm.at("base").get<std::string>();
  d.tip = arm.at("tip").get<std::string>();
  d.tool = arm.at("tool").get<std::string>();
  d.camera = arm.at("camera").get<std::string>();
  return RobotModel::from_urdf(d);
}
#endif

Geometry geometry(const RunData& r) {
  const auto& s = r.resolved();
  Geometry g;
  if (r.urdf_arm) {
#if VISFORCE_HAS_URDF
    g.urdf.emplace(urdf_arm(s.at("arm")));
    g.joints = static_cast<std::size_t>(g.urdf->dof());
#else
    throw std::invalid_argument(r.dir.string() + ": a run of a URDF arm: this visforce was built without the robot "
                                "layer (VISFORCE_WITH_URDF) that draws it");
#endif
  } else {
    g.l1 = s.at("arm").at("lengths")[0].get<double>();
  }
  g.x0 = s.at("wall").at("rest_point")[0].get<double>();
  const auto& cam = s.at("camera");
  double w = 640, h = 480;
  if (cam.contains("image_size") && cam["image_size"].is_array()) {
    w = cam["image_size"][0].get<double>();
    h = cam["image_size"][1].get<double>();
    g.nominal_image = false;
  }
  const double scale = cam.at("depth").get<double>() / cam.at("focal_length").get<double>();  // m per px
  g.half_w = 0.5 * w * scale;
  g.half_h = 0.5 * h * scale;
  return g;
}

std::optional<Pose> pose(const RunData& r, const Geometry& g, std::size_t k) {
  const CsvTable& t = r.trajectory;
  const auto tt = t.number(k, t.column("t")), x = t.number(k, t.column("x")), y = t.number(k, t.column("y")),
             th = t.number(k, t.column("theta")), xo = t.number(k, t.column("xo")), yo = t.number(k, t.column("yo"));
  if (!tt || !x || !y || !th || !xo || !yo) return std::nullopt;
  Eigen::VectorXd q(static_cast<Eigen::Index>(g.joints));
  for (std::size_t i = 0; i < g.joints; ++i) {
    const auto qi = t.number(k, t.column("q" + std::to_string(i + 1)));
    if (!qi) return std::nullopt;
    q[static_cast<Eigen::Index>(i)] = *qi;
  }
  Pose p;
  p.t = *tt;
  p.ee[0] = *x;
  p.ee[1] = *y;
  p.target[0] = *xo;
  p.target[1] = *yo;
  // The camera is the end-effector on the two-link arm; a URDF arm's is at (xc, yc).
  double cam[2] = {*x, *y};
#if VISFORCE_HAS_URDF
  if (g.urdf) {
    for (const Eigen::Vector3d& o : g.urdf->link_origins(q)) p.arm.push_back({o[0], o[1]});
    const auto xc = t.number(k, t.column("xc")), yc = t.number(k, t.column("yc"));
    if (!xc || !yc) return std::nullopt;
    cam[0] = *xc;
    cam[1] = *yc;
  }
#endif
  if (p.arm.empty()) p.arm = {{0.0, 0.0}, {g.l1 * std::cos(q[0]), g.l1 * std::sin(q[0])}, {*x, *y}};
  // p_wo = p_wc + (z_wo/λ) R(θ) f, eq. (4): the image's corners on the target plane.
  const auto corners = turned_rectangle(cam[0], cam[1], *th, g.half_w, g.half_h);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    p.footprint[i][0] = corners[i][0];
    p.footprint[i][1] = corners[i][1];
  }
  return p;
}

/// The samples at the animation's frame times.
std::vector<Pose> frames(const RunData& r, const Geometry& g) {
  std::vector<Pose> out;
  double next = 0;
  for (std::size_t k = 0; k < r.trajectory.rows(); ++k) {
    const auto p = pose(r, g, k);
    if (!p || p->t + 1e-9 < next) continue;  // 1e-9 s: below any output period, absorbs rounding of k/rate
    out.push_back(*p);
    next = static_cast<double>(out.size()) / kFramesPerSecond;
  }
  return out;
}

/// kStrobePoses poses equally spaced along the end-effector's path (where the arm moves, not where
/// it rests), the first and the last included.
std::vector<Pose> strobe(const RunData& r, const Geometry& g) {
  std::vector<Pose> all;
  for (std::size_t k = 0; k < r.trajectory.rows(); ++k) {
    if (auto p = pose(r, g, k)) all.push_back(*p);
  }
  if (all.empty()) return all;
  std::vector<double> arc(all.size(), 0.0);
  for (std::size_t k = 1; k < all.size(); ++k) {
    arc[k] = arc[k - 1] + std::hypot(all[k].ee[0] - all[k - 1].ee[0], all[k].ee[1] - all[k - 1].ee[1]);
  }
  std::vector<Pose> out;
  std::size_t k = 0;
  for (int i = 0; i < kStrobePoses; ++i) {
    const double want = arc.back() * i / (kStrobePoses - 1);
    while (k + 1 < all.size() && arc[k] < want) ++k;
    if (out.empty() || out.back().t != all[k].t) out.push_back(all[k]);
  }
  if (out.back().t != all.back().t) out.push_back(all.back());
  return out;
}

std::string pt(const double p[2]) { return format_exact(p[0]) + " " + format_exact(p[1]); }
std::string pt(const std::array<double, 2>& p) { return pt(p.data()); }

/// The arm's polyline, a point a line: the base written "0 0", as it always is at the origin.
std::string arm_points(const Pose& p, const std::string& after) {
  std::string s;
  for (std::size_t i = 0; i < p.arm.size(); ++i) {
    s += i == 0 && p.arm[0][0] == 0 && p.arm[0][1] == 0 ? std::string("0 0") : pt(p.arm[i]);
    s += after;
    s += '\n';
  }
  return s;
}

/// One gnuplot data block per part of a pose: 0 the arm, 1 the footprint, 2 the target, 3 the end-effector.
std::string pose_blocks(const Pose& p) {
  std::string s = arm_points(p, "");
  s += "\n";
  for (const auto& c : p.footprint) {
    s += pt(c);
    s += "\n";
  }
  s += "\n";
  s += pt(p.target);
  s += "\n\n";
  s += pt(p.ee);
  s += "\n";
  return s;
}

struct Box {
  double lo[2]{1e300, 1e300}, hi[2]{-1e300, -1e300};
  void add(double x, double y) {
    lo[0] = std::min(lo[0], x), lo[1] = std::min(lo[1], y);
    hi[0] = std::max(hi[0], x), hi[1] = std::max(hi[1], y);
  }
  void add(const Pose& p) {
    add(0, 0), add(p.ee[0], p.ee[1]), add(p.target[0], p.target[1]);
    for (const auto& a : p.arm) add(a[0], a[1]);
    for (const auto& c : p.footprint) add(c[0], c[1]);
  }
  std::string ranges(double margin) const {
    return "set xrange [" + format_exact(lo[0] - margin) + ":" + format_exact(hi[0] + margin) + "]\nset yrange [" +
           format_exact(lo[1] - margin) + ":" + format_exact(hi[1] + margin) + "]\n";
  }
};

std::string wall_object(const Geometry& g, const Box& b) {
  // The wall fills x < x0 (docs/paper-notes.md); drawn as a band kWallDepth deep behind its rest surface.
  return "set object 1 rect from " + format_exact(g.x0 - kWallDepth) + "," + format_exact(b.lo[1] - 1) + " to " + format_exact(g.x0) + "," +
         format_exact(b.hi[1] + 1) + " fc rgb \"#e3e3e3\" fs solid 1.0 border lc rgb \"#777777\" behind\n";
}

std::string legend_entries(const Geometry& g) {
  const std::string fp = g.nominal_image ? "camera footprint (nominal 640×480 px image)" : "camera footprint";
  return "keyentry with boxes fc rgb \"#e3e3e3\" fs solid 1.0 title \"wall, x < x_0\", \\\n"
         "     keyentry with lines lc rgb \"#333333\" lw 4 title \"arm\", \\\n"
         "     keyentry with lines lc rgb \"#009E73\" lw 2 title " + gnuplot_text(fp) + ", \\\n"
         "     keyentry with points lc rgb \"#D55E00\" pt 9 ps 2 title \"target p_{wo}\", \\\n"
         "     keyentry with lines lc rgb \"#0072B2\" lw 1 title \"end-effector path\"";
}

}  // namespace

void plot_arm(const std::vector<const RunData*>& runs, const PlotOptions& o, std::vector<std::filesystem::path>& w) {
  Box box;
  std::vector<Geometry> geo;
  std::vector<std::vector<Pose>> fr, st;
  for (const RunData* r : runs) {
    geo.push_back(geometry(*r));
    fr.push_back(frames(*r, geo.back()));
    st.push_back(strobe(*r, geo.back()));
    for (const Pose& p : fr.back()) box.add(p);
    for (const Pose& p : st.back()) box.add(p);
    box.add(geo.back().x0 - kWallDepth, 0);
  }
  // Data: the frames (one gnuplot index per frame) and each run's path (one index per run).
  // A URDF arm has a joint for each link between the base and the end-effector, not one elbow.
  bool chains = false;
  for (const RunData* r : runs) chains = chains || r->urdf_arm;
  const std::string points = chains ? "base, each joint, end-effector" : "base, elbow, end-effector";
  std::string frames_data = "# one index per frame; blocks: arm (" + points + "), footprint, target, end-effector [m]\n";
  std::string path_data = "# x y [m]: the end-effector's path, one index per run\n";
  std::string strobe_data = "# x y pose t: arm poses (" + points + ") [m, m, -, s], one index per run, one block per pose\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    for (const Pose& p : fr[i]) {
      frames_data += pose_blocks(p);
      frames_data += "\n\n";
    }
    path_data += trajectory_columns(*runs[i], {"x", "y"}) + "\n\n";
    for (std::size_t k = 0; k < st[i].size(); ++k) {
      const Pose& p = st[i][k];
      // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on " " + std::string.
      std::string after(1, ' ');
      after += std::to_string(k + 1);
      after += ' ';
      after += format_exact(p.t);
      strobe_data += arm_points(p, after);
      strobe_data += '\n';
    }
    strobe_data += "\n";
  }
  const std::string ff = write_data(o.out_dir, "arm__frames.dat", frames_data, w);
  const std::string pf = write_data(o.out_dir, "arm__paths.dat", path_data, w);
  const std::string sf = write_data(o.out_dir, "arm_strobe__poses.dat", strobe_data, w);

  // The animation.
  FigureStyle style{760, 900, 13};
  std::string g = gnuplot_preamble("arm", style, "The arm, the wall, the camera's footprint and the target, animated",
                                   FigureFormat::gif);
  g += box.ranges(0.05) + "set size ratio -1\nset xlabel \"x [m]\"\nset ylabel \"y [m]\"\nset key outside bottom center horizontal maxrows 5 font \",11\"\nset bmargin 10\n";
  std::size_t first = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::size_t n = fr[i].size();
    if (n == 0) continue;
    g += wall_object(geo[i], box);
    g += "array T" + std::to_string(i) + "[" + std::to_string(n) + "] = [";
    for (std::size_t k = 0; k < n; ++k) {
      if (k) g += ',';
      g += format_exact(fr[i][k].t);
    }
    g += "]\n";
    g += "do for [k=1:" + std::to_string(n) + "] {\n";
    g += "  set title sprintf(\"%s     t = %5.2f s\", " + gnuplot_text(runs[i]->folder) + ", T" + std::to_string(i) + "[k])\n";
    const std::string idx = "index (" + std::to_string(first) + " + k - 1)";
    g += "  plot \"" + pf + "\" index " + std::to_string(i) + " using 1:2 with lines lc rgb \"#0072B2\" lw 1 notitle, \\\n";
    g += "       \"" + ff + "\" " + idx + " every :::1::1 using 1:2 with lines lc rgb \"#009E73\" lw 2 notitle, \\\n";
    g += "       \"" + ff + "\" " + idx + " every :::0::0 using 1:2 with linespoints lc rgb \"#333333\" lw 4 pt 7 ps 1.2 notitle, \\\n";
    g += "       \"" + ff + "\" " + idx + " every :::2::2 using 1:2 with points lc rgb \"#D55E00\" pt 9 ps 2 notitle, \\\n";
    g += "       " + legend_entries(geo[i]) + "\n}\n";
    first += n;
  }
  render(o.out_dir, "arm", g, {FigureFormat::gif}, w);

  // The strobe picture: one panel per run, poses coloured by time.
  FigureStyle ss{700 * static_cast<int>(std::max<std::size_t>(runs.size(), 1)), 720, 13};
  std::string s = gnuplot_preamble("arm_strobe", ss, "Strobe picture of the arm: poses equally spaced along the end-effector's path");
  s += box.ranges(0.05) + "set size ratio -1\nset xlabel \"x [m]\"\nset ylabel \"y [m]\"\n";
  s += "set palette defined (0 \"#0d0887\", 0.5 \"#cc4778\", 1 \"#f89540\")\nset cblabel \"pose, in time order\"\n";
  s += "set key outside bottom center horizontal maxrows 3\nset bmargin 8\n";
  s += "set multiplot layout 1," + std::to_string(runs.size()) + "\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    s += wall_object(geo[i], box);
    s += "set title " + gnuplot_label(enhanced_literal(runs[i]->folder) + ": poses equally spaced along the path") + "\n";
    s += "set cbrange [1:" + std::to_string(std::max<std::size_t>(st[i].size(), 2)) + "]\nset cbtics 1\n";
    s += "set label 1 " + gnuplot_label(std::string("last pose: t = ").append(format_short(st[i].empty() ? 0.0 : st[i].back().t, 3)).append(" s")) +
         " at graph 0.03, graph 0.05 front\n";
    s += "plot \"" + pf + "\" index " + std::to_string(i) + " using 1:2 with lines lc rgb \"#0072B2\" lw 1 notitle, \\\n";
    s += "     \"" + sf + "\" index " + std::to_string(i) + " using 1:2:3 with linespoints lc palette lw 3 pt 7 ps 1 notitle, \\\n";
    s += "     keyentry with boxes fc rgb \"#e3e3e3\" fs solid 1.0 title \"wall, x < x_0\", \\\n";
    s += "     keyentry with lines lc rgb \"#0072B2\" lw 1 title \"end-effector path\", \\\n";
    s += "     keyentry with linespoints lc rgb \"#cc4778\" lw 3 pt 7 title \"arm poses (colour: order)\"\n";
  }
  s += "unset multiplot\n";
  render(o.out_dir, "arm_strobe", s, {FigureFormat::png}, w);
}

}  // namespace visforce::plot_detail
