#include "studies/io/provenance.h"

#include <algorithm>
#include <set>
#include <sstream>

#include <CLI/CLI.hpp>

#include "mission/run_config.h"

// Defined for this file only by studies/CMakeLists.txt (configure time).
#ifndef ROVERHM_VERSION
#error "ROVERHM_VERSION must be defined by studies/CMakeLists.txt"
#endif
#ifndef ROVERHM_GIT_COMMIT
#error "ROVERHM_GIT_COMMIT must be defined by studies/CMakeLists.txt"
#endif

namespace roverhm {

const char* RoverhmVersion() { return ROVERHM_VERSION; }
const char* RoverhmGitCommit() { return ROVERHM_GIT_COMMIT; }

nlohmann::json Provenance::ToJson() const {
  nlohmann::json j;
  j["roverhm_version"] = RoverhmVersion();
  j["git_commit"] = RoverhmGitCommit();
  j["command"] = command;
  j["config_layers"] = nlohmann::json::array();
  for (const ConfigLayer& l : config_layers)
    j["config_layers"].push_back({{"kind", l.kind}, {"source", l.source}});
  return j;
}

std::string Provenance::ToMarkdown() const {
  std::ostringstream md;
  md << "## Provenance\n\n"
     << "roverhm " << RoverhmVersion() << ", commit " << RoverhmGitCommit() << ", `roverhm " << command
     << "`. Configuration layers, in the order applied:\n\n";
  if (config_layers.empty()) md << "(none: the built-in defaults)\n";
  for (size_t i = 0; i < config_layers.size(); ++i)
    md << i + 1 << ". " << config_layers[i].kind << ": `" << config_layers[i].source << "`\n";
  return md.str();
}

std::string Provenance::ToLine() const {
  std::string line = std::string("roverhm ") + RoverhmVersion() + ", commit " + RoverhmGitCommit() + ", `roverhm " +
                     command + "`; layers:";
  if (config_layers.empty()) line += " none (the built-in defaults)";
  for (size_t i = 0; i < config_layers.size(); ++i)
    line += (i ? "; " : " ") + config_layers[i].kind + " " + config_layers[i].source;
  return line;
}

void Provenance::Add(const std::string& kind, const std::string& source) {
  if (!source.empty()) config_layers.push_back({kind, source});
}

void Provenance::AddPresets(const RunConfig& config) {
  for (const ConfigLayer& l : {ConfigLayer{"preset", config.preset}, ConfigLayer{"rover.preset", config.rover_preset}})
    if (std::find(config_layers.begin(), config_layers.end(), l) == config_layers.end()) Add(l.kind, l.source);
}

void Provenance::AddFlags(const CLI::App& cmd) {
  std::string flags;
  std::set<const CLI::Option*> seen;  // parse_order() lists an option once per occurrence
  for (const CLI::Option* opt : cmd.parse_order()) {
    if (opt->get_positional() || !seen.insert(opt).second) continue;
    flags += (flags.empty() ? "" : " ") + opt->get_name();
    if (opt->get_expected_min() == 0) continue;  // a flag
    std::string values;
    for (const std::string& v : opt->results()) values += (values.empty() ? "" : ",") + v;
    flags += " " + values;
  }
  Add("flags", flags);
}

}  // namespace roverhm
