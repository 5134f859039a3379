// The provenance check every command family's CLI test applies to its summary.json (or
// *_provenance.json): studies/io/provenance.h's fields are present, the version and commit are
// this build's, the command is `command`, and the config layers hold `layers` in that order
// (each {kind, a substring of its source}; other layers may come between them).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "studies/io/provenance.h"

namespace roverhm {

inline void ExpectProvenance(const nlohmann::json& provenance, const std::string& command,
                             const std::vector<std::pair<std::string, std::string>>& layers,
                             const std::string& where) {
  SCOPED_TRACE(where);
  ASSERT_TRUE(provenance.is_object()) << "no provenance object";
  EXPECT_EQ(provenance.value("roverhm_version", ""), RoverhmVersion());
  EXPECT_EQ(provenance.value("git_commit", ""), RoverhmGitCommit());
  EXPECT_EQ(provenance.value("command", ""), command);
  ASSERT_TRUE(provenance.contains("config_layers") && provenance["config_layers"].is_array());
  size_t next = 0;
  for (const auto& [kind, source] : layers) {
    bool found = false;
    for (; next < provenance["config_layers"].size() && !found; ++next) {
      const nlohmann::json& l = provenance["config_layers"][next];
      found = l.value("kind", "") == kind && l.value("source", "").find(source) != std::string::npos;
    }
    EXPECT_TRUE(found) << "no layer {" << kind << ", ..." << source << "...} in order in "
                       << provenance["config_layers"].dump();
  }
}

}  // namespace roverhm
