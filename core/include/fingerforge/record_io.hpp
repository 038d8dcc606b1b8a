// Grasp records as one JSON line each, exact: every double survives the round trip bit for bit
// (shortest round-trip decimal; NaN and infinities as the strings "nan", "inf", "-inf"), so a
// record that travelled between MPI ranks or through a shard file makes the same outputs as
// one simulated in place. Poses are the 12 numbers of [R | p] (metres), row by row.
#pragma once
#include <string>
#include <string_view>

#include "fingerforge/grasp_record.hpp"

namespace ff {

/// One line of JSON, no trailing newline.
std::string record_to_json_line(const GraspRecord& r);
/// The record of record_to_json_line. InputError naming `where` (file:line) on anything else.
GraspRecord record_from_json_line(std::string_view line, const std::string& where);

}  // namespace ff
