#pragma once
// Text helpers the sweep's files share: whole files, CSV fields and the index that starts a row.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace visforce::sweep_detail {

/// The whole file; throws std::invalid_argument naming it when it cannot be read.
std::string read_text(const std::filesystem::path& path);

/// Appends one CSV field: quoted when it holds a comma, a quote or a line break (RFC 4180); line
/// breaks become spaces so that every row is one line.
void append_field(std::string& out, std::string_view v);

/// The number of fields of one CSV line as append_field writes them (RFC 4180 quoting); 0 when a
/// quoted field is not closed or a quote stands inside an unquoted field.
std::size_t csv_field_count(std::string_view line);

/// Field `k` (from 0) of one CSV line as append_field writes it, quotes and all; empty when the
/// line has fewer fields.
std::string_view csv_field(std::string_view line, std::size_t k);

/// The run index at the start of a row of sweep.csv or the journal; false when the line is not a row.
bool row_index(std::string_view line, std::size_t& index);

}  // namespace visforce::sweep_detail
