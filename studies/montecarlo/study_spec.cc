#include "studies/montecarlo/study_spec.h"

#include "core/config/number_text.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <cctype>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/config/field_table.h"
#include "core/random/random_stream.h"

namespace roverhm {

namespace {


// A vary key resolved in the run configuration's field table.
struct VaryKey {
  std::string key;     // canonical (new) spelling
  std::string stream;  // random-stream name: the old spelling where the key had one
  KeyTarget<RunConfig> target;
  bool text = false, integer = false;
};

// The canonical key of `spelled` (an old spelling of a vary key or of a run-configuration key:
// warned about at `where`), resolved in the field table; nullopt for an unknown key.
std::optional<VaryKey> ResolveVaryKey(const std::string& spelled, const std::string& where) {
  VaryKey v;
  v.key = spelled;
  v.stream = spelled;
  for (const RenamedKey& r : StudyVaryRenamedKeys())
    if (r.old_key == spelled) {
      WarnRenamedKey(where, r);
      v.key = r.new_key;
    }
  for (const RenamedKey& r : StudyVaryRenamedKeys())
    if (r.new_key == v.key) v.stream = r.old_key;  // draws keep the stream of the old spelling
  std::optional<KeyTarget<RunConfig>> t = FindKey(RunConfigFields(), v.key);
  if (t && !t->field->renamed.old_key.empty()) {
    WarnRenamedKey(where, t->field->renamed);
    v.key = v.stream = t->field->renamed.new_key;
    t = FindKey(RunConfigFields(), v.key);
  }
  if (!t) return std::nullopt;
  v.target = *t;
  v.integer = t->doc.type == "integer";
  v.text = t->doc.type != "number" && !v.integer;
  return v;
}


// Standard normal CDF.
double Phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// FNV-1a over text, printed as 16 hex digits.
std::string Hash(const std::string& text) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  std::ostringstream os;
  os << std::hex;
  os.width(16);
  os.fill('0');
  os << h;
  return os.str();
}

[[noreturn]] void FailAt(const YamlMap& m, const YAML::Node& n, const std::string& key,
                         const std::string& what) {
  throw ConfigError(m.Where(n) + ": " + (m.path().empty() ? "" : m.path() + ".") + key + ": " +
                    what);
}

double Number(const YamlMap& m, const YAML::Node& e, const std::string& key) {
  double v = NAN;
  try {
    v = e.as<double>();
  } catch (const YAML::Exception&) {
    FailAt(m, e, key, "expected a number, got '" + e.Scalar() + "'");
  }
  if (!std::isfinite(v)) FailAt(m, e, key, "expected a finite number");
  return v;
}

std::vector<double> Numbers(const YamlMap& m, const YAML::Node& n, const std::string& key,
                            size_t count) {
  if (!n.IsSequence() || n.size() != count)
    FailAt(m, n, key, "expected a list of " + std::to_string(count) + " numbers");
  std::vector<double> v;
  for (const YAML::Node& e : n) v.push_back(Number(m, e, key));
  return v;
}

// `key` as spelled in the file; `layer`: the configuration the values apply to (every constant,
// choice and bound is applied to a copy of it, so a value the key refuses is refused here).
Distribution ParseDistribution(YamlMap& parent, const std::string& key, const VaryKey& vk, const RunConfig& layer) {
  const YAML::Node n = parent.Raw(key);
  Distribution d;
  d.where = parent.Where(n);
  d.stream = vk.stream;
  d.text = vk.text;
  const bool text = vk.text;
  // A value (as YAML text) the key must accept.
  auto check_value = [&](const YAML::Node& e, const std::string& v) {
    RunConfig scratch = layer;
    try {
      ApplyKey(vk.target, v, parent.Where(e), scratch);
    } catch (const ConfigError& ex) {
      throw ConfigError(std::string(ex.what()) + " (a value of " + parent.path() + "." + key + ")");
    }
  };
  if (n.IsScalar()) {
    d.kind = Distribution::Kind::kConstant;
    if (text) {
      d.choices = {n.Scalar()};
    } else {
      d.args = {Number(parent, n, key)};
    }
    check_value(n, text ? n.Scalar() : RoundTripText(d.args[0]));
    return d;
  }
  if (!n.IsMap()) FailAt(parent, n, key, "expected a constant or a distribution mapping");
  YamlMap m(n, parent.file(), parent.path().empty() ? key : parent.path() + "." + key);
  const std::vector<std::string> kinds = {"uniform", "uniform_int", "normal", "truncated_normal",
                                          "choice"};
  std::string found;
  for (const std::string& k : kinds)
    if (m.Has(k)) {
      if (!found.empty()) FailAt(parent, n, key, "more than one distribution: " + found + ", " + k);
      found = k;
    }
  if (found.empty())
    FailAt(parent, n, key,
           "unknown distribution (allowed: uniform, uniform_int, normal, truncated_normal, choice)");
  const YAML::Node a = m.Raw(found);
  if (found == "choice") {
    d.kind = Distribution::Kind::kChoice;
    if (!a.IsSequence() || a.size() == 0) FailAt(m, a, "choice", "expected a non-empty list");
    for (const YAML::Node& e : a) {
      if (!e.IsScalar()) FailAt(m, e, "choice", "expected scalar values");
      check_value(e, text ? e.Scalar() : RoundTripText(Number(m, e, "choice")));
      d.choices.push_back(e.Scalar());
    }
    std::vector<double> w(d.choices.size(), 1.0);
    if (m.Has("weights")) {
      w = Numbers(m, m.Raw("weights"), "weights", d.choices.size());
      double sum = 0;
      for (double x : w) {
        if (x < 0) FailAt(m, m.Raw("weights"), "weights", "weights must be >= 0");
        sum += x;
      }
      if (!(sum > 0)) FailAt(m, m.Raw("weights"), "weights", "weights must not all be 0");
    }
    double sum = 0, total = 0;
    for (double x : w) total += x;
    for (double x : w) d.weights.push_back((sum += x) / total);
    d.weights.back() = 1.0;
  } else {
    if (text) FailAt(parent, n, key, "'" + found + "' is numeric; use choice or a constant for " + key);
    if (found == "uniform") {
      d.kind = Distribution::Kind::kUniform;
      d.args = Numbers(m, a, found, 2);
      if (!(d.args[0] < d.args[1])) FailAt(m, a, found, "bad bounds: need lo < hi");
    } else if (found == "uniform_int") {
      d.kind = Distribution::Kind::kUniformInt;
      d.args = Numbers(m, a, found, 2);
      for (double& x : d.args)
        if (x != std::floor(x)) FailAt(m, a, found, "bounds must be integers");
      if (!(d.args[0] <= d.args[1])) FailAt(m, a, found, "bad bounds: need lo <= hi");
    } else if (found == "normal") {
      d.kind = Distribution::Kind::kNormal;
      d.args = Numbers(m, a, found, 2);
      if (!(d.args[1] > 0)) FailAt(m, a, found, "standard deviation must be > 0");
    } else {
      d.kind = Distribution::Kind::kTruncatedNormal;
      d.args = Numbers(m, a, found, 4);
      const double mu = d.args[0], sd = d.args[1], lo = d.args[2], hi = d.args[3];
      if (!(sd > 0)) FailAt(m, a, found, "standard deviation must be > 0");
      if (!(lo < hi)) FailAt(m, a, found, "bad bounds: need lo < hi");
      if (Phi((hi - mu) / sd) - Phi((lo - mu) / sd) < 1e-3)
        FailAt(m, a, found, "bounds hold less than 0.1% of the normal's mass");
    }
  }
  if (vk.integer && d.kind != Distribution::Kind::kUniformInt &&
      d.kind != Distribution::Kind::kChoice && d.kind != Distribution::Kind::kConstant)
    FailAt(parent, n, key, "integer key: use uniform_int, choice or a constant");
  // The support's bounds (uniform, uniform_int, truncated_normal) must be values of the key.
  if (d.kind == Distribution::Kind::kUniform || d.kind == Distribution::Kind::kUniformInt)
    for (double bound : d.args) check_value(a, RoundTripText(bound));
  if (d.kind == Distribution::Kind::kTruncatedNormal)
    for (double bound : {d.args[2], d.args[3]}) check_value(a, RoundTripText(bound));
  m.Finish();
  return d;
}

std::map<std::string, Distribution> ParseVary(YamlMap& parent, const RunConfig& layer) {
  std::map<std::string, Distribution> out;
  if (!parent.Has("vary")) return out;
  const YAML::Node n = parent.Raw("vary");
  if (!n.IsMap()) FailAt(parent, n, "vary", "expected a mapping KEY: DIST");
  YamlMap v(n, parent.file(), parent.path().empty() ? "vary" : parent.path() + ".vary");
  for (const auto& kv : n) {
    const std::string key = kv.first.Scalar();
    const std::optional<VaryKey> k = ResolveVaryKey(key, v.Where(kv.first));
    if (!k) {
      std::string old;
      for (const RenamedKey& r : StudyVaryRenamedKeys()) old += (old.empty() ? "" : ", ") + r.old_key;
      FailAt(v, kv.first, key,
             "unknown key to vary (valid: a key of docs/config_keys.md with a single value, e.g. "
             "terrain.synthetic.seed, observer.mismatch.mass_scale, monitor.heading_threshold.c; an item key "
             "faults[i].onset_s or mission.waypoints[i].x_m; old spellings: " + old + ")");
    }
    if (k->key == "seed" || k->key == "run_index")
      FailAt(v, kv.first, key, "the study sets " + k->key + " of every run; it cannot vary");
    if (out.count(k->key))
      FailAt(v, kv.first, key, "the same key as another vary entry (" + k->key + ")");
    if (k->key.rfind("faults[", 0) == 0) {
      // magnitude_deg is another unit of magnitude: one distribution per fault magnitude.
      const std::string item = k->key.substr(0, k->key.find('.') + 1);
      if ((k->target.key == "magnitude" && out.count(item + "magnitude_deg")) ||
          (k->target.key == "magnitude_deg" && out.count(item + "magnitude")))
        FailAt(v, kv.first, key, "vary " + item + "magnitude or " + item + "magnitude_deg, not both");
    }
    out[k->key] = ParseDistribution(v, key, *k, layer);
  }
  v.Finish();
  return out;
}

void ReadConfigOverrides(YamlMap& parent, RunConfig& config) {
  if (!parent.Has("config")) return;
  YamlMap c = parent.Child("config");
  ReadRunConfig(c, config, /*complete=*/false);  // later layers and samples complete it
}

// Whether a vary key can change a condition between keys that RunConfig::Validate checks (a
// fault onset before the end of the mission, the sample count).
bool ChangesCrossKeyConditions(const std::string& key) {
  const auto ends_with = [&key](const std::string& tail) {
    return key.size() >= tail.size() && key.compare(key.size() - tail.size(), tail.size(), tail) == 0;
  };
  return key == "mission.kind" || key == "mission.duration_s" || key == "sensors.sample_period_s" ||
         (key.rfind("faults[", 0) == 0 && (ends_with(".onset_s") || ends_with(".type")));
}

// A group's configuration is complete when nothing sampled can change the conditions between
// its keys; otherwise each run is checked when it is made (MakeStudyRun) and an invalid one
// becomes an error record.
void CheckGroupConfig(const StudyGroup& g) {
  for (const auto& [key, d] : g.vary)
    if (ChangesCrossKeyConditions(key)) return g.config.ValidateFields();
  g.config.Validate();
}

// Applies the sampled values in the order of the key table (a key that resets its section —
// mission.kind, rover.preset, preset — before the keys it resets; list items in index order),
// as one config file with those keys would: the result never depends on the file's key order.
void ApplyAll(const std::map<std::string, SampledValue>& sampled, const std::map<std::string, Distribution>& vary,
              RunConfig& c) {
  struct Item {
    const Field<RunConfig>* field;
    long index;
    const std::string* key;
  };
  std::vector<Item> order;
  for (const auto& [key, v] : sampled) {
    const std::optional<KeyTarget<RunConfig>> t = FindKey(RunConfigFields(), key);
    if (!t) throw std::logic_error("ApplyAll: unresolved vary key " + key);
    order.push_back({t->field, t->index, &key});
  }
  std::stable_sort(order.begin(), order.end(), [](const Item& a, const Item& b) {
    if (a.field != b.field) return a.field < b.field;  // table order: the table is one vector
    return a.index < b.index;
  });
  for (const Item& i : order) {
    const std::optional<KeyTarget<RunConfig>> t = FindKey(RunConfigFields(), *i.key);
    try {
      ApplyKey(*t, sampled.at(*i.key).ToString(), vary.at(*i.key).where, c);
    } catch (const ConfigError& e) {
      throw std::invalid_argument(e.what());
    }
  }
  // A sampled rover parameter moves the quantities derived from it (a sampled derived key
  // stays as sampled).
  DeriveRunConfig(c);
}

}  // namespace

std::string FingerprintHash(const std::string& text) { return Hash(text); }

StudyLayers ReadStudyLayers(YamlMap& root, const std::string& base_dir) {
  StudyLayers layers;
  RunConfig& base = layers.config;
  if (root.Has("base")) {
    std::string path;
    root.Read("base", path);
    std::filesystem::path p(path);
    if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
    std::string text;
    try {
      text = ReadConfigFileText(p.string());
    } catch (const ConfigError& e) {
      root.Fail("base", e.what());
    }
    YamlMap base_map = YamlMap::LoadString(text, p.string());
    ReadRunConfig(base_map, base, /*complete=*/false);
    layers.base_path = p.string();
  }
  ReadConfigOverrides(root, base);
  layers.vary = ParseVary(root, base);
  return layers;
}

const std::vector<RenamedKey>& StudyVaryRenamedKeys() {
  static const std::vector<RenamedKey> keys = {
      {"terrain.seed", "terrain.synthetic.seed", ""},
      {"start.x_m", "mission.start.x_m", ""},
      {"start.y_m", "mission.start.y_m", ""},
      {"start.heading_deg", "mission.start.heading_deg", ""},
      {"target.x_m", "mission.waypoints[-1].x_m", ""},
      {"target.y_m", "mission.waypoints[-1].y_m", ""},
      {"fault.type", "faults[0].type", ""},
      {"fault.onset_s", "faults[0].onset_s", ""},
      {"fault.magnitude", "faults[0].magnitude", ""},
      {"fault.magnitude_deg", "faults[0].magnitude_deg", ""},
      {"fault.wheel", "faults[0].wheel", ""},
      {"mismatch.mass_scale", "observer.mismatch.mass_scale", ""},
      {"mismatch.motor_resistance_scale", "observer.mismatch.motor_resistance_scale", ""},
      {"mismatch.motor_torque_scale", "observer.mismatch.motor_torque_scale", ""},
      {"mismatch.friction_scale", "observer.mismatch.friction_scale", ""},
      {"soil.peak_friction_coefficient", "rover.peak_friction_coefficient", ""}};
  return keys;
}

std::string Distribution::BriefReport() const {
  std::ostringstream os;
  auto list = [&](const char* name) {
    os << name << "(";
    for (size_t i = 0; i < args.size(); ++i) os << (i ? ", " : "") << RoundTripText(args[i]);
    os << ")";
  };
  switch (kind) {
    case Kind::kConstant:
      if (!choices.empty()) os << choices[0];
      else os << RoundTripText(args[0]);
      break;
    case Kind::kUniform: list("uniform"); break;
    case Kind::kUniformInt: list("uniform_int"); break;
    case Kind::kNormal: list("normal"); break;
    case Kind::kTruncatedNormal: list("truncated_normal"); break;
    case Kind::kChoice:
      os << "choice(";
      for (size_t i = 0; i < choices.size(); ++i)
        os << (i ? ", " : "") << choices[i] << "@" << RoundTripText(weights[i]);
      os << ")";
      break;
  }
  return os.str();
}

std::string SampledValue::ToString() const { return is_text ? text : RoundTripText(number); }

SampledValue Sample(const Distribution& d, uint64_t seed, uint64_t run_index) {
  const RandomStream rs(seed, run_index, "mc:" + d.stream);
  SampledValue v;
  auto from_text = [&](const std::string& s) {
    if (d.text) {
      v.is_text = true;
      v.text = s;
    } else {
      v.number = std::stod(s);
    }
  };
  switch (d.kind) {
    case Distribution::Kind::kConstant:
      if (!d.choices.empty()) from_text(d.choices[0]);
      else v.number = d.args[0];
      break;
    case Distribution::Kind::kUniform:
      v.number = d.args[0] + (d.args[1] - d.args[0]) * rs.Uniform(0);
      break;
    case Distribution::Kind::kUniformInt: {
      const double n = d.args[1] - d.args[0] + 1;
      v.number = d.args[0] + std::min(n - 1, std::floor(n * rs.Uniform(0)));
      break;
    }
    case Distribution::Kind::kNormal:
      v.number = d.args[0] + d.args[1] * rs.Normal(0);
      break;
    case Distribution::Kind::kTruncatedNormal: {
      // Rejection on the counter k = 0, 1, 2, ...: deterministic per (seed, run, key). With the
      // parse-time check P ≥ 1e-3 the chance of needing more than 20000 draws is < e^-20.
      v.number = NAN;
      for (uint64_t k = 0; k < 20000; ++k) {
        const double x = d.args[0] + d.args[1] * rs.Normal(k / 2, static_cast<int>(k % 2));
        if (x > d.args[2] && x < d.args[3]) {
          v.number = x;
          break;
        }
      }
      if (std::isnan(v.number))
        throw std::invalid_argument(d.stream + ": truncated normal rejection failed (" + d.where + ")");
      break;
    }
    case Distribution::Kind::kChoice: {
      const double u = rs.Uniform(0);
      size_t i = 0;
      while (i + 1 < d.weights.size() && u > d.weights[i]) ++i;
      from_text(d.choices[i]);
      break;
    }
  }
  return v;
}

std::string StudySpec::Fingerprint() const {
  std::ostringstream os;
  os << "seed " << seed << "\nroc";
  for (double s : roc_scales) os << " " << RoundTripText(s);
  for (const StudyGroup& g : groups) {
    os << "\ngroup " << g.name << "\n" << WriteRunConfig(g.config);
    for (const auto& [k, d] : g.vary) os << "vary " << k << " = " << d.BriefReport() << "\n";
  }
  return Hash(os.str());
}

std::vector<uint64_t> StudySpec::RunIndices() const {
  std::vector<uint64_t> out;
  for (size_t g = 0; g < groups.size(); ++g)
    for (long j = 0; j < groups[g].runs; ++j) out.push_back(g * kRunsPerGroupStride + j);
  return out;
}

long StudySpec::TotalRuns() const {
  long n = 0;
  for (const StudyGroup& g : groups) n += g.runs;
  return n;
}

namespace {
// The section get(config) that every group shares; throws naming `command` and the first group
// that differs.
template <class Get>
const auto& CommonSection(const std::vector<StudyGroup>& groups, const std::string& command, const char* what,
                          Get get) {
  const auto& first = get(groups.front().config);
  for (const StudyGroup& g : groups)
    if (!(get(g.config) == first))
      throw std::invalid_argument(command + ": every group of the study must use the same " + what +
                                  " parameters (group '" + g.name + "' differs)");
  return first;
}
}  // namespace

const HealthMonitorParams& StudySpec::CommonMonitor(const std::string& command) const {
  return CommonSection(groups, command, "monitor", [](const RunConfig& c) -> const auto& { return c.monitor; });
}

const ScoringParams& StudySpec::CommonScoring(const std::string& command) const {
  return CommonSection(groups, command, "scoring", [](const RunConfig& c) -> const auto& { return c.scoring; });
}

const StudyGroup& StudySpec::GroupOf(uint64_t run_index) const {
  const uint64_t g = run_index / kRunsPerGroupStride;
  if (g >= groups.size() || static_cast<long>(run_index % kRunsPerGroupStride) >= groups[g].runs)
    throw std::invalid_argument("run " + std::to_string(run_index) + " is not part of study " + source);
  return groups[g];
}

StudySpec ParseStudySpec(const std::string& yaml_text, const std::string& source_name,
                         const std::string& base_dir) {
  YamlMap root = YamlMap::LoadString(yaml_text, source_name);
  StudySpec spec;
  spec.source = source_name;
  root.Read("seed", spec.seed);
  root.Read("quick_runs", spec.quick_runs, 1, 1000000);
  StudyLayers layers = ReadStudyLayers(root, base_dir);
  spec.base_path = layers.base_path;
  RunConfig& base = layers.config;
  if (root.Has("roc_scales")) {
    if (root.Raw("roc_scales").IsSequence() && root.Raw("roc_scales").size() > kMaxRocScales)
      root.Fail("roc_scales", std::to_string(root.Raw("roc_scales").size()) + " scale factors, more than the limit of " +
                                  std::to_string(kMaxRocScales));
    root.Read("roc_scales", spec.roc_scales);
    if (spec.roc_scales.empty()) root.Fail("roc_scales", "expected a non-empty list");
    for (double s : spec.roc_scales)
      if (!(s > 0) || !std::isfinite(s)) root.Fail("roc_scales", "scale factors must be finite and > 0");
    std::sort(spec.roc_scales.begin(), spec.roc_scales.end());
  } else {
    // 0.25 … 4 in steps of 2^(1/16) ≈ 1.044: on the paper study the adaptive thresholds'
    // false-alarm rate falls from 17 % to 0.4 % between the scales 0.84 and 1 (one step of a
    // 2^(1/4) grid), so a coarser grid cannot compare the curves at false-alarm rates of 1–5 %.
    for (int i = 0; i <= 64; ++i) spec.roc_scales.push_back(std::pow(2.0, -2.0 + i / 16.0));
  }
  spec.targets = ReadStudyTargets(root);
  const std::map<std::string, Distribution>& top_vary = layers.vary;
  if (!root.Has("groups")) root.Fail("groups", "a study needs a list of groups");
  const YAML::Node groups = root.Raw("groups");
  if (!groups.IsSequence() || groups.size() == 0)
    FailAt(root, groups, "groups", "expected a non-empty list of groups");
  std::set<std::string> names;
  int i = 0;
  for (const YAML::Node& gn : groups) {
    YamlMap g(gn, root.file(), "groups[" + std::to_string(i++) + "]");
    if (!gn.IsMap()) g.Fail("name", "each group must be a mapping");
    StudyGroup group;
    g.Read("name", group.name);
    const bool valid_name = !group.name.empty() &&
        std::all_of(group.name.begin(), group.name.end(), [](unsigned char ch) {
          return std::isalnum(ch) || ch == '_' || ch == '.' || ch == '-';
        });
    if (!valid_name)
      g.Fail("name", "expected a name of letters, digits, '_', '.', '-'");
    if (!names.insert(group.name).second) g.Fail("name", "duplicate group name '" + group.name + "'");
    if (!g.Has("runs")) g.Fail("runs", "each group needs a run count");
    g.Read("runs", group.runs, 1, static_cast<long>(kRunsPerGroupStride));
    if (spec.TotalRuns() + group.runs > kMaxStudyRuns)
      g.Fail("runs", "the study's groups add up to more than the limit of " + std::to_string(kMaxStudyRuns) + " runs");
    group.config = base;
    ReadConfigOverrides(g, group.config);
    group.vary = top_vary;
    for (auto& [k, d] : ParseVary(g, group.config)) group.vary[k] = d;
    g.Finish();
    try {
      CheckGroupConfig(group);
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      throw ConfigError(g.WhereKey("config." + what.substr(0, what.find_first_of(" :="))) +
                        ": group '" + group.name + "': " + what);
    }
    spec.groups.push_back(std::move(group));
  }
  root.Finish();
  return spec;
}

StudySpec LoadStudySpec(const std::string& path) {
  const std::filesystem::path p(path);
  return ParseStudySpec(ReadConfigFileText(path), path,
                        p.has_parent_path() ? p.parent_path().string() : ".");
}

bool StudyGroup::FaultFree() const {
  if (config.FirstFault() != nullptr) return false;
  for (const auto& [key, d] : vary)
    if (key.rfind("faults[", 0) == 0 && key.size() > 5 && key.compare(key.size() - 5, 5, ".type") == 0) return false;
  return true;
}

void ApplyConfigFile(StudySpec& spec, const std::string& path) {
  YamlMap overlay = YamlMap::LoadFile(path);
  for (StudyGroup& g : spec.groups) {
    const bool fault_free = g.FaultFree();
    try {
      ReadRunConfig(overlay, g.config, /*complete=*/false);
    } catch (const ConfigError& e) {
      throw ConfigError(std::string(e.what()) + " (--config applied over group '" + g.name + "')");
    }
    // The study decides which groups are fault-free: an overlay's faults (a rover file that
    // holds one) apply to the faulty groups only.
    if (fault_free) g.config.faults.clear();
    try {
      CheckGroupConfig(g);
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      throw ConfigError(overlay.WhereKey(what.substr(0, what.find_first_of(" :="))) + ": " + what +
                        " (--config applied over group '" + g.name + "')");
    }
  }
}

void ResizeStudy(StudySpec& spec, long runs_per_group, bool quick) {
  if (runs_per_group < 0) throw std::invalid_argument("--runs must be >= 1");
  for (StudyGroup& g : spec.groups) {
    if (runs_per_group > 0) g.runs = runs_per_group;
    if (quick) g.runs = std::min(g.runs, spec.quick_runs);
  }
  if (spec.TotalRuns() > kMaxStudyRuns)
    throw std::invalid_argument("--runs " + std::to_string(runs_per_group) + ": " + std::to_string(spec.groups.size()) +
                                " groups of " + std::to_string(runs_per_group) + " runs are more than the limit of " +
                                std::to_string(kMaxStudyRuns) + " runs of a study (" + spec.source + ")");
}

StudyRun MakeStudyRun(const StudySpec& spec, uint64_t run_index) {
  const StudyGroup& g = spec.GroupOf(run_index);
  StudyRun run;
  run.run_index = run_index;
  run.group = g.name;
  run.config = g.config;
  run.config.seed = spec.seed;
  run.config.run_index = run_index;
  for (const auto& [key, d] : g.vary) run.sampled[key] = Sample(d, spec.seed, run_index);
  try {
    ApplyAll(run.sampled, g.vary, run.config);
    run.config.Validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("run " + std::to_string(run_index) + " (group " + g.name +
                                "): sampled configuration is invalid: " + e.what());
  }
  return run;
}

}  // namespace roverhm
