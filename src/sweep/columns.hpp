#pragma once
// sweep.csv's result fields, private to the sweep layer: the summary's scalars and the
// certificate's, in the order of sweep_columns.
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "visforce/analysis/certify.hpp"
#include "visforce/config.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/chain/chain_certify.hpp"
#endif
#include "visforce/sweep/sweep_spec.hpp"

namespace visforce::sweep_detail {

/// sweep.csv's first line: sweep_columns, comma-separated, ending in a newline.
std::string csv_header(const SweepSpec& spec);

/// The result fields between status and message: the summary's, and the certificate's when
/// certify is on.
std::size_t result_columns(const SweepSpec& spec);
/// The certificate's fields, for both loops.
std::size_t certificate_columns(const SweepSpec& spec);

/// Appends ",value" for each of the summary's scalar fields, from summary.json's content and the
/// run's event count.
void append_summary(std::string& out, const SweepSpec& spec, const nlohmann::ordered_json& summary, std::size_t events);
/// Appends ",value" for each of one loop's certificate fields.
void append_certificate(std::string& out, const LoopCertificate& c);
#if VISFORCE_HAS_URDF
void append_certificate(std::string& out, const ChainLoopCertificate& c);
#endif

}  // namespace visforce::sweep_detail
