// `visforce report`.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "visforce/report/report.hpp"

namespace visforce::cli {

Command add_report(CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  auto dir = std::make_shared<std::string>();
  auto notes = std::make_shared<std::string>("docs/paper-notes.md");
  auto timings = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("report", "write report.md and report.html for a folder of runs and figures");
  cmd->add_option("dir", *dir, "the folder with the run folders and the figures (e.g. out/paper)")->required();
  cmd->footer("Example: visforce report out/paper --paper-notes docs/paper-notes.md\n"
              "Exit status: 0 written; 2 bad input; 1 a file (docs/command-line.md)");
  cmd->add_option("--paper-notes", *notes, "docs/paper-notes.md, whose loose ends the report lists");
  cmd->add_option("--timings", *timings, "a file of \"step<TAB>seconds\" lines (default DIR/report_data/timings.tsv if present)");
  return {cmd, [o, dir, notes, timings] {
            o->dir = *dir;
            o->paper_notes = *notes;
            o->timings = timings->empty() ? std::filesystem::path(*dir) / kReportDataFolder / "timings.tsv"
                                          : std::filesystem::path(*timings);
            if (!std::filesystem::is_directory(o->dir)) throw BadInput(*dir + ": not a folder");
            for (const auto& f : write_report(*o)) std::cout << f.string() << "\n";
            return kOk;
          }};
}

}  // namespace visforce::cli
