#include "studies/calibrate/trace_store.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "studies/io/atomic_file.h"

namespace roverhm {

namespace {

namespace fs = std::filesystem;

constexpr const char* kMagic = "roverhm-trace 1\n";

class Writer {
 public:
  void U64(uint64_t v) { Raw(&v, sizeof v); }
  void F64(double v) { Raw(&v, sizeof v); }
  void Text(const std::string& s) {
    U64(s.size());
    out_.append(s);
  }
  void Column(const std::vector<double>& v) {
    if (!v.empty()) Raw(v.data(), v.size() * sizeof(double));
  }
  void Raw(const void* p, size_t n) { out_.append(static_cast<const char*>(p), n); }
  const std::string& str() const { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& data, std::string path) : data_(data), path_(std::move(path)) {}
  uint64_t U64() {
    uint64_t v;
    Raw(&v, sizeof v);
    return v;
  }
  double F64() {
    double v;
    Raw(&v, sizeof v);
    return v;
  }
  std::string Text() {
    const uint64_t n = U64();
    Need(n);
    std::string s = data_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  void Column(std::vector<double>& v, uint64_t n) {
    Need(n * sizeof(double));
    v.resize(n);
    if (n) std::memcpy(v.data(), data_.data() + pos_, n * sizeof(double));
    pos_ += n * sizeof(double);
  }
  void Raw(void* p, size_t n) {
    Need(n);
    std::memcpy(p, data_.data() + pos_, n);
    pos_ += n;
  }
  bool AtEnd() const { return pos_ == data_.size(); }

 private:
  void Need(uint64_t n) const {
    if (n > data_.size() - pos_)
      throw std::runtime_error(path_ + ": truncated trace file (byte " + std::to_string(pos_) + " of " +
                               std::to_string(data_.size()) + ")");
  }
  const std::string& data_;
  std::string path_;
  size_t pos_ = 0;
};

// The monitor keys a trace depends on (header comment); everything else back to its default.
HealthMonitorParams TraceRelevantMonitor(const HealthMonitorParams& m) {
  HealthMonitorParams r;
  r.terrain = m.terrain;
  r.vitals.voltage_signal = m.vitals.voltage_signal;
  r.vitals.heading_rate_source = m.vitals.heading_rate_source;
  r.vitals.reference = m.vitals.reference;
  r.vitals.accel_smoothing_s = m.vitals.accel_smoothing_s;
  r.vitals.distance_rate_smoothing_s = m.vitals.distance_rate_smoothing_s;
  r.vitals.heading_rate_smoothing_s = m.vitals.heading_rate_smoothing_s;
  r.vitals.voltage_rate_smoothing_s = m.vitals.voltage_rate_smoothing_s;
  return r;
}

}  // namespace

std::string TraceKey(const RunConfig& config) {
  RunConfig c = config;
  c.monitor = TraceRelevantMonitor(config.monitor);
  return WriteRunConfig(c);
}

TraceStore::TraceStore(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (!fs::is_directory(dir_))
    throw std::invalid_argument("--traces " + dir_ + ": not a directory and cannot be created" +
                                (ec ? " (" + ec.message() + ")" : std::string()));
}

std::string TraceStore::PathOf(uint64_t run_index) const {
  return (fs::path(dir_) / ("run-" + std::to_string(run_index) + ".trace")).string();
}

std::optional<StoredRun> TraceStore::Load(uint64_t run_index, const std::string& key) const {
  const std::string path = PathOf(run_index);
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string data = buf.str();
  const size_t magic = std::strlen(kMagic);
  if (data.size() < magic || data.compare(0, magic, kMagic) != 0) return std::nullopt;
  Reader r(data, path);
  std::string skip(magic, '\0');
  r.Raw(skip.data(), magic);
  if (r.Text() != key) return std::nullopt;
  StoredRun s;
  RunRecord& rec = s.record;
  rec.run_index = r.U64();
  if (rec.run_index != run_index) throw std::runtime_error(path + ": holds run " + std::to_string(rec.run_index));
  rec.group = r.Text();
  rec.seed = r.U64();
  rec.mission_kind = r.Text();
  rec.fault_type = r.Text();
  rec.fault_wheel = r.Text();
  rec.fault_onset_s = r.F64();
  rec.fault_magnitude = r.F64();
  rec.status = ParseRunStatus(r.Text(), path);
  rec.config_yaml = r.Text();
  RunTrace& t = s.trace;
  t.onset_s = r.F64();
  t.sample_period_s = r.F64();
  const uint64_t n = r.U64();
  const uint64_t channels = r.U64();
  if (channels != kPaperChannelCount && channels != kResidualChannelCount)
    throw std::runtime_error(path + ": " + std::to_string(channels) + " residual channels");
  r.Column(t.t_s, n);
  std::vector<double> active;
  r.Column(active, n);
  t.active.resize(n);
  for (uint64_t k = 0; k < n; ++k) t.active[k] = active[k] != 0.0 ? 1 : 0;
  r.Column(t.accel, n);
  r.Column(t.distance_rate, n);
  r.Column(t.heading_rate, n);
  r.Column(t.voltage_rate, n);
  for (uint64_t c = 0; c < channels; ++c) {
    r.Column(t.residual[c], n);
    r.Column(t.command[c], n);
  }
  r.Column(t.map_slope, n);
  r.Column(t.map_roughness_m, n);
  if (!r.AtEnd()) throw std::runtime_error(path + ": trailing bytes after the trace");
  t.Validate(path);
  return s;
}

void TraceStore::Save(const std::string& key, const RunRecord& rec, const RunTrace& t) const {
  Writer w;
  w.Raw(kMagic, std::strlen(kMagic));
  w.Text(key);
  w.U64(rec.run_index);
  w.Text(rec.group);
  w.U64(rec.seed);
  w.Text(rec.mission_kind);
  w.Text(rec.fault_type);
  w.Text(rec.fault_wheel);
  w.F64(rec.fault_onset_s);
  w.F64(rec.fault_magnitude);
  w.Text(ToString(rec.status));
  w.Text(rec.config_yaml);
  w.F64(t.onset_s);
  w.F64(t.sample_period_s);
  w.U64(static_cast<uint64_t>(t.size()));
  const int channels = t.ChannelCount();
  w.U64(static_cast<uint64_t>(channels));
  w.Column(t.t_s);
  std::vector<double> active(t.active.begin(), t.active.end());
  w.Column(active);
  w.Column(t.accel);
  w.Column(t.distance_rate);
  w.Column(t.heading_rate);
  w.Column(t.voltage_rate);
  for (int c = 0; c < channels; ++c) {
    w.Column(t.residual[c]);
    w.Column(t.command[c]);
  }
  w.Column(t.map_slope);
  w.Column(t.map_roughness_m);
  WriteFileAtomically(PathOf(rec.run_index), w.str());
}

}  // namespace roverhm
