// JSON of the reports that several commands write (evaluation, design, align).
#pragma once
#include <nlohmann/json.hpp>

#include "fingerforge/capture.hpp"
#include "fingerforge/evaluation.hpp"
#include "fingerforge/quality.hpp"

namespace ff::cli {

nlohmann::json counts_json(const OutcomeCounts& c);
/// Indices, Q, weights, outcome counts, alignment details and warnings. Timings are not in it,
/// so that two identical runs give identical JSON.
nlohmann::json quality_json(const QualityReport& q, const Scenario& s);
/// Prints the indices as a small table on stdout.
void print_quality(const QualityReport& q);
/// The capture analysis per axis (reach in mm or deg, and why not) and its printout.
nlohmann::json capture_json(const CaptureAnalysis& c);
void print_capture(const CaptureAnalysis& c);

}  // namespace ff::cli
