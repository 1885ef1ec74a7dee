// A run folder as `visforce plot` and `visforce report` read it. The input holds its files, each
// after a line "--- NAME" (summary.json, trajectory.csv, and camera.csv or certificate.json when
// given), written into a report folder's run folder. Refused as bad input, or read by load_run and
// by the plot's data builders (not gnuplot) and write_report.
#include "fuzz_common.hpp"
#include "report/plot_detail.hpp"
#include "visforce/io/run_data.hpp"
#include "visforce/report/report.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  using namespace visforce;
  static const fs::path report = fuzz::scratch() / "report";
  static const fs::path run = report / "fuzz_run";
  fs::remove_all(report);
  fs::create_directories(run);
  for (const auto& [name, content] :
       fuzz::split_files(std::string_view(reinterpret_cast<const char*>(data), size))) {
    if (name == "summary.json" || name == "trajectory.csv" || name == "camera.csv" || name == "certificate.json") {
      fuzz::write_file(run / name, content);
    }
  }
  fuzz::expect_bad_input_only([&] {
    const RunData r = load_run(run);
    const std::vector<const RunData*> group{&r};
    (void)plot_detail::run_label(r, group);
    (void)plot_detail::line_spec(r, group);
    (void)plot_detail::gains_text(r);
    (void)plot_detail::sensing_label(r);
    (void)plot_detail::control_rate_label(r);
    for (const std::vector<std::string>& columns :
         {std::vector<std::string>{"t", "xi1", "xi2"}, {"t", "F_ex", "c_ey"}, {"t", "cx", "cy"}, {"x", "y"}}) {
      if (r.trajectory.find_column(columns[0]) && r.trajectory.find_column(columns[1])) {
        (void)plot_detail::trajectory_columns(r, columns);
      }
    }
    if (plot_detail::has_camera(r)) (void)plot_detail::detected_virtual_image(r);
  });
  fuzz::expect_bad_input_only([&] { write_report(ReportOptions{report, {}, {}}); });
  return 0;
}
