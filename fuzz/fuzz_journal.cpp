// sweep.journal as a resumed sweep reads it (Journal::open) for sweeps/gain_a_robustness.yaml,
// shards 1/1 and 2/3. An input that does not start with '#' gets the shard's own header line, so
// that the rows are reached. Refused as bad input, or opened: then the rows read back are the
// shard's, once each, and the file is cut back to its complete lines.
#include "fuzz_common.hpp"
#include "sweep/journal.hpp"
#include "visforce/sweep/sweep_spec.hpp"

namespace {

namespace fs = std::filesystem;
using namespace visforce;

void open_journal(const fs::path& path, const SweepSpec& spec, SweepShard shard, std::string_view input) {
  const std::string header = "# visforce sweep journal " + spec.identity + " shard " + std::to_string(shard.index) +
                             "/" + std::to_string(shard.count) + " runs " + std::to_string(spec.run_count()) + "\n";
  std::string text;
  if (input.empty() || input[0] != '#') text = header;
  text.append(input);
  // A header cut short (a full disk when it was written) is written afresh: the file is then the header.
  const bool header_cut_short = text.size() < header.size() && header.compare(0, text.size(), text) == 0;
  fuzz::write_file(path, text);
  fuzz::expect_bad_input_only([&] {
    std::map<std::size_t, std::string> done;
    sweep_detail::Journal::open(path, spec, shard, done);
    for (const auto& [index, row] : done) {
      if (index >= spec.run_count() || !shard.contains(index)) fuzz::finding("a row outside the shard was read back");
      if (row.empty() || row.back() != '\n' || text.find(row) == std::string::npos) {
        fuzz::finding("row " + std::to_string(index) + " is not a complete line of the journal");
      }
    }
    const auto kept = fs::file_size(path);
    if (header_cut_short) {
      if (kept != header.size() || !done.empty()) fuzz::finding("a header cut short was not written afresh");
      return;
    }
    if (kept > text.size() || (kept < text.size() && text[kept - 1] != '\n') ||
        (kept < text.size() && text.find('\n', kept) != std::string::npos)) {
      fuzz::finding("the journal was not cut back to its complete lines (" + std::to_string(kept) + " bytes kept)");
    }
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fs::path dir = fuzz::scratch() / "journal";
  static const SweepSpec spec = [] {
    fs::create_directories(dir / "sweeps");
    fs::copy(fs::path(VISFORCE_SOURCE_DIR) / "scenarios", dir / "scenarios");
    fs::copy_file(fs::path(VISFORCE_SOURCE_DIR) / "sweeps" / "gain_a_robustness.yaml",
                  dir / "sweeps" / "gain_a_robustness.yaml");
    return load_sweep_file((dir / "sweeps" / "gain_a_robustness.yaml").string());
  }();
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  open_journal(dir / "sweep.journal", spec, SweepShard{1, 1}, input);
  open_journal(dir / "sweep.journal", spec, SweepShard{2, 3}, input);
  return 0;
}
