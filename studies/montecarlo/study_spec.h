// A Monte Carlo study: which missions to run and what varies from run to run.
//
// Study file (YAML; every key optional except `groups`; unknown keys rejected, errors name
// file:line:col):
//
//   seed: 2024             # study seed, 0 … 2^64−1. Run i's randomness = f(seed, i, stream name) only
//   base: run.yaml         # RunConfig file every run starts from (path relative to the study
//                          # file; a regular file of at most kMaxConfigFileBytes)
//   config: {...}          # inline RunConfig overrides on top of `base` (RunConfig YAML layout,
//                          # mission/run_config.h)
//   quick_runs: 3          # runs per group with --quick (CI size)
//   roc_scales: [0.5, 1, 2]  # threshold scale factors for the ROC curves (default 0.25…4, 65 log-spaced)
//   vary: {KEY: DIST, ...} # distributions applied to every group
//   targets: [...]         # what the report judges (studies/montecarlo/study_targets.h: metric,
//                          # at_least|at_most, fault, mission, residual, threshold, magnitude range)
//   groups:                # ≥ 1; runs of group g have indices g·1e6 + j, j = 0 … runs−1
//     - name: nominal      # unique, [A-Za-z0-9_.-]
//       runs: 500          # ≥ 1 (--runs N overrides every group's count)
//       config: {...}      # RunConfig overrides for this group
//       vary: {KEY: DIST}  # the group's own distributions (a key here wins over the top level)
//
// Precedence (each layer changes only the keys it names, docs/config_keys.md):
//   defaults < base < top-level config < the group's config < --config overlay < vary samples
// with one exception: a fault-free group (no fault after its own config, and no faults[i].type
// among its vary keys) stays fault-free under an overlay that holds faults; the overlay's
// `faults:` replaces the faults of the other groups (vary faults[i].* keys still apply on top).
// A sampled configuration that is invalid (e.g. faults[0].onset_s at or after
// mission.duration_s) makes that run an error record, not a failed study.
//
// Because a run's index does not depend on the group sizes, a --quick study is a prefix of the
// full one, and raising `runs` later with --resume only adds runs.
//
// KEY (what varies): a key of the run configuration, spelled as in a config file
// (docs/config_keys.md), with a single value — e.g.
//   terrain.synthetic.seed                 synthetic terrain seed (integer)
//   mission.start.x_m, mission.start.y_m, mission.start.heading_deg   start pose [m, deg]
//   mission.kind                           straight | serpentine; as in a file, it resets the
//                                          start, waypoints and duration to the kind's
//   rover.peak_friction_coefficient        the plant's peak wheel-soil friction coefficient
//   observer.mismatch.mass_scale, .motor_resistance_scale, .motor_torque_scale,
//   .friction_scale                        observer model error factors (1 = exact)
//   monitor.heading_threshold.c, ...       any monitor or scoring parameter
// or an item key of a list:
//   faults[i].type|onset_s|magnitude|magnitude_deg|wheel   fault i (i = the number of faults
//                                          appends one: faults[0].* creates the first fault)
//   mission.waypoints[i].x_m|y_m           waypoint i [m]; i = −1: the last one, the target
// A sampled value is applied exactly as a config file naming only that key would apply it (the
// same field table: the key's range is checked, a reset key resets its section), in the order
// of the key table (so mission.kind before mission.start.*), never in the file's order.
// Number and integer keys take every distribution (integer keys: uniform_int, choice or a
// constant); other keys (choices, flags) a constant or a choice. Constants, choices and the
// bounds of uniform, uniform_int and truncated_normal must be values the key accepts.
// Old spellings are read with a warning naming the new key (StudyVaryRenamedKeys):
//   terrain.seed → terrain.synthetic.seed, start.* → mission.start.*, target.* →
//   mission.waypoints[-1].*, fault.* → faults[0].*, mismatch.* → observer.mismatch.*,
//   soil.peak_friction_coefficient → rover.peak_friction_coefficient
// (and a run-configuration key's own old spellings, e.g. monitor.detection.* → scoring.*).
// Sensor noise realisations are always different per run (streams keyed by (seed, i)).
//
// DIST:
//   3.5                                  constant (or a string for choice-valued keys)
//   {uniform: [lo, hi]}                  lo < hi
//   {uniform_int: [lo, hi]}              integers lo … hi inclusive
//   {normal: [mean, sd]}                 sd > 0
//   {truncated_normal: [mean, sd, lo, hi]}  rejection sampling; P(lo < X < hi) ≥ 1e-3 required
//   {choice: [a, b, ...], weights: [...]}   weights optional (≥ 0, not all 0)
// A draw for KEY in run i uses RandomStream(seed, i, "mc:" + STREAM): independent of thread and
// process count, of the other keys and of the order of keys in the file. STREAM is the key's
// old spelling where it has one (terrain.seed for terrain.synthetic.seed, fault.onset_s for
// faults[0].onset_s, ...), otherwise the key: a study draws the same values under either
// spelling, and the same as before the keys were renamed.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/config/yaml_reader.h"
#include "mission/run_config.h"
#include "studies/montecarlo/study_targets.h"

namespace roverhm {

struct Distribution {
  enum class Kind { kConstant, kUniform, kUniformInt, kNormal, kTruncatedNormal, kChoice };
  Kind kind = Kind::kConstant;
  std::vector<double> args;            // numeric parameters, see the table above
  std::vector<std::string> choices;    // kChoice (and string constants): the values as text
  std::vector<double> weights;         // kChoice: normalised cumulative weights
  std::string where;                   // file:line:col of the definition, for messages
  std::string stream;                  // random-stream name (see the header comment)
  bool text = false;                   // values are text (choice-valued keys), not numbers
  // Text form for fingerprints and reports: "uniform(3, 20)".
  std::string BriefReport() const;
};

// One sampled value: numeric, or text (choice of names).
struct SampledValue {
  double number = 0.0;
  std::string text;     // non-empty for text values
  bool is_text = false;
  std::string ToString() const;
};

// Draws the value of d for run `run_index` (see header comment).
SampledValue Sample(const Distribution& d, uint64_t seed, uint64_t run_index);

struct StudyGroup {
  std::string name;
  long runs = 1;
  RunConfig config;                              // base + top config + group config
  std::map<std::string, Distribution> vary;      // KEY (new spelling) → DIST; top level merged with the group's
  // No fault after the study's own layers and no faults[i].type among the vary keys.
  bool FaultFree() const;
};

constexpr uint64_t kRunsPerGroupStride = 1000000;  // run index = group · stride + j
// Sizes a study file drives, bounded before anything is allocated (a message names the key):
// all runs of all groups (after --runs / --quick), and the ROC grid (every run stores one
// point per scale).
constexpr long kMaxStudyRuns = 10000000;
constexpr size_t kMaxRocScales = 1000;

struct StudySpec {
  std::string source;                 // study file path (or a name)
  std::string base_path;              // the `base:` file as opened (empty: none); provenance only
  uint64_t seed = 1;
  long quick_runs = 3;
  std::vector<double> roc_scales;
  std::vector<StudyGroup> groups;
  std::vector<StudyTarget> targets;   // judged by the report; not part of the fingerprint

  // A short hash of everything that determines run results except the group sizes: two
  // studies with the same fingerprint give identical records for the same run index.
  std::string Fingerprint() const;
  // Run indices in execution order (group by group), sizes after --runs/--quick.
  std::vector<uint64_t> RunIndices() const;
  long TotalRuns() const;
  // The monitor parameters every group shares (calibrate, tune); throws std::invalid_argument
  // naming `command` and the first group that differs.
  const HealthMonitorParams& CommonMonitor(const std::string& command) const;
  // The scoring parameters every group shares (tune), likewise.
  const ScoringParams& CommonScoring(const std::string& command) const;
  // Group of a run index; throws std::out_of_range for an index outside the study.
  const StudyGroup& GroupOf(uint64_t run_index) const;
};

// The old spellings of vary keys (read with a warning naming the new key).
const std::vector<RenamedKey>& StudyVaryRenamedKeys();

// The layers a study file shares with other study kinds (detectability): `base` (a path relative
// to base_dir), the top-level `config` over it and the top-level `vary`, read from `root` with
// the same rules and messages as a Monte Carlo study. Throws ConfigError (file:line:col).
struct StudyLayers {
  RunConfig config;                            // defaults < base < config
  std::map<std::string, Distribution> vary;
  std::string base_path;                       // the `base:` file as opened (empty: none)
};
StudyLayers ReadStudyLayers(YamlMap& root, const std::string& base_dir);

// The short hash (16 hex digits, FNV-1a) that Fingerprint() uses, of any text.
std::string FingerprintHash(const std::string& text);

// Parses a study file; throws ConfigError (file:line:col) or std::invalid_argument.
StudySpec LoadStudySpec(const std::string& path);
StudySpec ParseStudySpec(const std::string& yaml_text, const std::string& source_name,
                         const std::string& base_dir);

// Reads a RunConfig YAML file (e.g. a calibration.yaml) over every group's configuration
// (--config of montecarlo, calibrate and tune), keeping fault-free groups fault-free (see the
// precedence above). Throws ConfigError naming file:line:col.
void ApplyConfigFile(StudySpec& spec, const std::string& path);

// Applies --runs (per group, when > 0) and --quick (min(runs, quick_runs)).
void ResizeStudy(StudySpec& spec, long runs_per_group, bool quick);

// The complete RunConfig of run `run_index`, with the sampled values it used (key → value).
struct StudyRun {
  uint64_t run_index = 0;
  std::string group;
  RunConfig config;
  std::map<std::string, SampledValue> sampled;
};
StudyRun MakeStudyRun(const StudySpec& spec, uint64_t run_index);

}  // namespace roverhm
