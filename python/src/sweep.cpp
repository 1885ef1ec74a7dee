// visforce.sweep: run_sweep with the GIL released, then its sweep.csv as columns of numpy arrays.
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "visforce/sweep/sweep.hpp"

namespace visforce::python {
namespace {

// One line of sweep.csv split into its fields (RFC 4180 quoting as sweep.csv writes it: a quoted
// field doubles its quotes; no field holds a line break). False when a quote is not closed.
bool split_fields(std::string_view line, std::vector<std::string>& fields) {
  fields.clear();
  std::string field;
  std::size_t i = 0;
  while (true) {
    field.clear();
    if (i < line.size() && line[i] == '"') {
      ++i;
      while (true) {
        if (i >= line.size()) return false;
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        field += line[i++];
      }
      if (i < line.size() && line[i] != ',') return false;
    } else {
      const std::size_t comma = std::min(line.find(',', i), line.size());
      field.assign(line.substr(i, comma - i));
      i = comma;
    }
    fields.push_back(field);
    if (i >= line.size()) return true;
    ++i;  // the comma
  }
}

// The whole field as a double; std::from_chars is correctly rounded, so the 17-digit text that
// sweep.csv holds reads back to the value that was written.
bool parse_number(const std::string& s, double& v) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && ec == std::errc() && end == s.data() + s.size();
}

// A column of the table as read, before it becomes a numpy array (made with the GIL held).
struct Column {
  std::string name;
  enum Kind { integer, number, text } kind = number;
  std::vector<double> numbers;
  std::vector<long long> integers;
  std::vector<std::string> texts;
};

// sweep.csv's columns: "index" as integers; status, message, the certificate's run_status and any
// grid key with a value that is not a number as text; every other column as float64, NaN where the
// field is empty (an invalid or failed run, or a value the run does not have).
std::vector<Column> read_table(const SweepSpec& spec, const std::filesystem::path& csv) {
  std::ifstream in(csv, std::ios::binary);
  if (!in) throw std::runtime_error(csv.string() + ": cannot be read after the sweep");
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> header, fields;
  std::string line;
  const std::vector<std::string> names = sweep_columns(spec);
  if (!std::getline(in, line) || !split_fields(line, header) || header != names) {
    throw std::runtime_error(csv.string() + ": its header is not this sweep's columns");
  }
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (!split_fields(line, fields) || fields.size() != names.size()) {
      throw std::runtime_error(csv.string() + ": a row does not have the " + std::to_string(names.size()) + " fields of the header");
    }
    rows.push_back(fields);
  }

  const std::size_t grid_end = 1 + spec.grid.size();
  const std::set<std::string> texts = {"status", "message", "certificate.known.run_status",
                                       "certificate.unknown.run_status"};
  std::vector<Column> out(names.size());
  for (std::size_t c = 0; c < names.size(); ++c) {
    Column& col = out[c];
    col.name = names[c];
    if (c == 0) {
      col.kind = Column::integer;
      for (const auto& r : rows) {
        long long v = 0;
        const auto [end, ec] = std::from_chars(r[c].data(), r[c].data() + r[c].size(), v);
        if (ec != std::errc() || end != r[c].data() + r[c].size()) {
          throw std::runtime_error(csv.string() + ": index " + r[c] + " is not an integer");
        }
        col.integers.push_back(v);
      }
      continue;
    }
    bool numeric = !texts.count(col.name);
    double v = 0;
    for (const auto& r : rows) {
      if (!numeric) break;
      // A grid value is YAML text and never empty; elsewhere empty means no value.
      if (!(r[c].empty() && c >= grid_end) && !parse_number(r[c], v)) numeric = false;
    }
    col.kind = numeric ? Column::number : Column::text;
    for (const auto& r : rows) {
      if (numeric) {
        col.numbers.push_back(r[c].empty() ? NAN : (parse_number(r[c], v), v));
      } else {
        col.texts.push_back(r[c]);
      }
    }
  }
  return out;
}

py::object column_array(const Column& c) {
  switch (c.kind) {
    case Column::integer: {
      py::array_t<long long> a(static_cast<py::ssize_t>(c.integers.size()));
      std::copy(c.integers.begin(), c.integers.end(), a.mutable_data());
      return a;
    }
    case Column::number: {
      py::array_t<double> a(static_cast<py::ssize_t>(c.numbers.size()));
      std::copy(c.numbers.begin(), c.numbers.end(), a.mutable_data());
      return a;
    }
    case Column::text:
    default: {
      py::list items;
      for (const auto& s : c.texts) items.append(py::str(s));
      return py::module_::import("numpy").attr("array")(items, py::arg("dtype") = "object");
    }
  }
}

}  // namespace

void bind_sweep(py::module_& m) {
  m.def(
      "_sweep",
      [](const std::filesystem::path& file, const std::filesystem::path& out, unsigned threads,
         const std::optional<std::string>& shard, const py::object& progress) {
        SweepOptions o;
        o.out = out;
        o.threads = threads;
        if (shard) o.shard = parse_shard(*shard);
        // The callback's first exception, raised once the sweep has finished and written its files.
        std::optional<py::error_already_set> callback_error;
        if (!progress.is_none()) {
          o.progress = [&progress, &callback_error](const SweepProgress& p) {
            // run_sweep calls this from one thread at a time, a worker's or this one's.
            py::gil_scoped_acquire hold;
            if (callback_error) return;
            try {
              progress(p.done, p.total, p.resumed, p.elapsed);
            } catch (py::error_already_set& e) {
              callback_error.emplace(std::move(e));
            }
          };
        }
        std::optional<SweepSpec> spec;
        SweepProgress done;
        std::vector<Column> table;
        {
          py::gil_scoped_release free;
          spec.emplace(load_sweep_file(file.string()));
          done = run_sweep(*spec, o);
          table = read_table(*spec, out / "sweep.csv");
        }
        if (callback_error) throw std::move(*callback_error);
        py::dict columns;
        for (const Column& c : table) columns[py::str(c.name)] = column_array(c);
        return py::make_tuple(columns, done.done, done.resumed, done.elapsed);
      },
      py::arg("file"), py::arg("out"), py::arg("threads") = 0, py::arg("shard") = py::none(),
      py::arg("progress") = py::none(),
      "(sweep.csv's columns, runs in the table, runs resumed from the journal, seconds); use visforce.sweep.");
}

}  // namespace visforce::python
