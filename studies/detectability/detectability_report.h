// Report of a detectability study (detectability_study.h), written into the study directory:
//   summary.md     the one-line answer per fault type and alarm family, the fault-free levels
//                  per setting, and per fault type a table of every cell (answer, bracket
//                  interval, each evaluation as magnitude: k/n)
//   summary.csv    one row per cell (fault × setting × family × window), same content
//   summary.json   the same, machine-readable
//   map_<fault>.{png,svg,dat,gp}   heat map per fault type: panels family × window × mission,
//                  cells onset (x) × roughness (y), colour log10 of the minimum detectable
//                  magnitude (motor failure: the detection probability), the value printed
// One-line answer: for each window and mission, the largest minimum magnitude over the
// setting's onset × roughness cells (the magnitude detected in every cell) with the range
// beside it: "gyro-offset (adaptive): within 1 s: 1.2 deg on straight (0.8–1.2 over 4
// cells), 2.5 deg on serpentine (...); within 5 s: ...". A cell whose bracket's upper end was
// not detected makes the mission's answer "> hi".
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "studies/detectability/detectability_study.h"
#include "studies/io/provenance.h"

namespace roverhm {

// The one-line answers, one per fault type and alarm family (adaptive first).
std::vector<std::string> DetectabilityAnswers(const DetectabilitySpec& spec, const DetectabilityResult& result);

std::string DetectabilityMarkdown(const DetectabilitySpec& spec, const DetectabilityResult& result,
                                  const std::string& title);
std::string DetectabilityCsv(const DetectabilitySpec& spec, const DetectabilityResult& result);
nlohmann::json DetectabilityJson(const DetectabilitySpec& spec, const DetectabilityResult& result);

// Writes every file above into `dir`, summary.json with "provenance" and summary.md ending with
// its section (studies/io/provenance.h). A missing gnuplot is reported on stderr, not fatal.
void WriteDetectabilityReport(const DetectabilitySpec& spec, const DetectabilityResult& result,
                              const Provenance& provenance, const std::string& dir, const std::string& title);

}  // namespace roverhm
