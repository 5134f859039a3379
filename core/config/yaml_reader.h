// Strict YAML reading for configs and study files.
//
// Every error names the file, line and column (1-based) and the dotted key path:
//   "mission.yaml:12:5: monitor.health.sigma_accel: expected a number > 0, got -1"
// A mapping read through a YamlMap must consume every key it contains; Finish() rejects
// leftovers with the list of valid keys ("unknown key 'sigmaa' in monitor.health (valid:
// sigma_accel, sigma_heading_rate, ...)").
//
// Nothing is dropped: a duplicate key (or section) in any mapping and a second document
// ('---') are errors naming the line.
// Files are checked before they are read: a config or study path must name a regular file
// (not a directory, device such as /dev/zero, or FIFO) of at most kMaxConfigFileBytes.
#pragma once

#include <functional>
#include <memory>
#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace roverhm {

// Bad input (exit code 1, studies/io/exit_codes.h): an invalid_argument with a location.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Largest config or study file read (1 MiB; the shipped files are a few kB).
constexpr uintmax_t kMaxConfigFileBytes = 1u << 20;

// The contents of a config or study file; throws ConfigError "<path>: <reason>" when the path
// is not a regular readable file or is larger than kMaxConfigFileBytes.
std::string ReadConfigFileText(const std::string& path);

class YamlMap {
 public:
  // Parses a whole file; throws ConfigError with file:line:col on syntax errors.
  static YamlMap LoadFile(const std::string& path);
  static YamlMap LoadString(const std::string& text, const std::string& source_name);

  YamlMap(YAML::Node node, std::string file, std::string path);

  bool Has(const std::string& key) const;
  // Optional scalar readers: leave `out` untouched if the key is absent.
  void Read(const std::string& key, double& out, double min = -1e300, double max = 1e300,
            bool min_exclusive = false);
  void Read(const std::string& key, int& out, int min = -2147483647, int max = 2147483647);
  void Read(const std::string& key, long& out, long min, long max);
  // Seeds and indices: 0 … 2^64 − 1, decimal digits only (core/config/number_text.h).
  void Read(const std::string& key, uint64_t& out);
  void Read(const std::string& key, bool& out);
  void Read(const std::string& key, std::string& out, const std::vector<std::string>& allowed = {});
  void Read(const std::string& key, std::vector<double>& out);
  // Sub-mapping (must be a mapping if present); returns an empty map if absent.
  YamlMap Child(const std::string& key);
  // Sequence of mappings or scalars, for custom parsing.
  YAML::Node Raw(const std::string& key);
  // Declares `key` as valid without reading it (documented but handled elsewhere).
  void Accept(const std::string& key);

  // Rejects keys that were never read, listing the valid ones.
  void Finish() const;

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;
  std::string Where(const YAML::Node& n) const;
  // file:line:col of the dotted key `dotted` below this map ("faults[0].onset_s"); of its
  // deepest present prefix (or of this map) when the key itself is absent.
  std::string WhereKey(const std::string& dotted) const;
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  bool defined() const { return node_.IsDefined() && !node_.IsNull(); }
  const YAML::Node& node() const { return node_; }

 private:
  std::string Dotted(const std::string& key) const;
  YAML::Node node_;
  std::string file_, path_;
  std::shared_ptr<std::set<std::string>> used_;
};

}  // namespace roverhm
