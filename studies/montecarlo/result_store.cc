#include "studies/montecarlo/result_store.h"

#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/plant/rover_state.h"
#include "studies/io/atomic_file.h"

namespace roverhm {

namespace {

constexpr const char* kSchemaVersion = "5";  // 2: status column holds RunStatus text; 3: residual families, isolation;
                                             // 4: one scoring rule (detected excludes false alarms), at_risk_s;
                                             // 5: isolation decisions (first, final, every revision)

enum class ColType { kInt, kReal, kText };
struct Column {
  std::string name;
  ColType type;
};

std::string DetPrefix(int r, int k) {
  return std::string(ToString(kResiduals[r])) + "_" + ToString(kThresholdKinds[k]) + "_";
}

// The runs table, in order. Bind and read below follow this order exactly.
const std::vector<Column>& RunColumns() {
  static const std::vector<Column> cols = [] {
    std::vector<Column> c = {
        {"run_index", ColType::kInt},        {"grp", ColType::kText},
        {"seed", ColType::kInt},             {"status", ColType::kText},
        {"reason", ColType::kText},          {"mission_kind", ColType::kText},
        {"fault_type", ColType::kText},      {"fault_wheel", ColType::kText},
        {"fault_onset_s", ColType::kReal},   {"fault_magnitude", ColType::kReal},
        {"completed", ColType::kInt},        {"mission_time_s", ColType::kReal},
        {"health_min", ColType::kReal},      {"health_min_time_s", ColType::kReal},
        {"health_min_after_onset", ColType::kReal}};
    for (int r = 0; r < kResidualCount; ++r)
      for (int k = 0; k < 2; ++k) {
        const std::string p = DetPrefix(r, k);
        c.push_back({p + "first_alarm_s", ColType::kReal});
        c.push_back({p + "delay_s", ColType::kReal});
        c.push_back({p + "false_alarm", ColType::kInt});
        c.push_back({p + "at_risk_s", ColType::kReal});
        c.push_back({p + "detected", ColType::kInt});
      }
    // Isolation: the final and the first decision as scalar columns (for the CSV and SQL
    // queries; written, not read back), every decision as JSON (read back).
    for (const char* which : {"", "first_"}) {
      c.push_back({std::string("isolated_") + which + "fault", ColType::kText});
      c.push_back({std::string("isolated_") + which + "wheel", ColType::kText});
      c.push_back({std::string("isolated_") + which + "side", ColType::kText});
      c.push_back({std::string("isolation_") + which + "time_s", ColType::kReal});
    }
    c.push_back({"isolation_revisions", ColType::kInt});
    c.push_back({"isolation_decisions", ColType::kText});
    for (const char* n : {"steps", "rhs_evals", "jac_evals"}) c.push_back({n, ColType::kInt});
    c.push_back({"wall_s", ColType::kReal});
    c.push_back({"simulated_s", ColType::kReal});
    c.push_back({"sampled", ColType::kText});
    c.push_back({"roc", ColType::kText});
    c.push_back({"config_yaml", ColType::kText});
    return c;
  }();
  return cols;
}

// A value of one column of one record, as SQLite will store it.
struct Value {
  ColType type;
  int64_t i = 0;
  double d = NAN;
  std::string s;
};

nlohmann::json RocJson(const RunRecord& r) {
  nlohmann::json j = nlohmann::json::object();
  for (int a = 0; a < kResidualCount; ++a)
    for (int k = 0; k < 2; ++k) {
      const RocRecord& roc = r.roc[a][k];
      nlohmann::json delays = nlohmann::json::array();
      for (double d : roc.delay_s) delays.push_back(std::isnan(d) ? nlohmann::json() : nlohmann::json(d));
      j[ToString(kResiduals[a])][ToString(kThresholdKinds[k])] = {{"false_alarm", roc.false_alarm},
                                                                   {"delay_s", delays}};
    }
  return j;
}

void RocFromJson(const std::string& text, RunRecord& r) {
  if (text.empty()) return;
  const nlohmann::json j = nlohmann::json::parse(text);
  for (int a = 0; a < kResidualCount; ++a)
    for (int k = 0; k < 2; ++k) {
      const auto& e = j.at(ToString(kResiduals[a])).at(ToString(kThresholdKinds[k]));
      RocRecord& roc = r.roc[a][k];
      roc.false_alarm = e.at("false_alarm").get<std::vector<uint8_t>>();
      roc.delay_s.clear();
      for (const auto& d : e.at("delay_s")) roc.delay_s.push_back(d.is_null() ? NAN : d.get<double>());
    }
}

nlohmann::json DecisionsJson(const IsolationResult& iso) {
  nlohmann::json j = nlohmann::json::array();
  for (const IsolationDecision& d : iso.decisions)
    j.push_back({{"fault", d.fault}, {"wheel", d.wheel}, {"side", d.side},
                 {"time_s", std::isnan(d.time_s) ? nlohmann::json() : nlohmann::json(d.time_s)},
                 {"decided_s", std::isnan(d.decided_s) ? nlohmann::json() : nlohmann::json(d.decided_s)},
                 {"row", d.row}, {"strength", d.strength}, {"evidence", d.evidence}});
  return j;
}

IsolationResult DecisionsFromJson(const std::string& text, uint64_t run_index) {
  IsolationResult iso;
  if (text.empty()) return iso;
  try {
    auto number = [](const nlohmann::json& v) { return v.is_null() ? NAN : v.get<double>(); };
    for (const nlohmann::json& e : nlohmann::json::parse(text)) {
      IsolationDecision d;
      d.fault = e.at("fault").get<std::string>();
      d.wheel = e.at("wheel").get<int>();
      d.side = e.at("side").get<int>();
      d.time_s = number(e.at("time_s"));
      d.decided_s = number(e.at("decided_s"));
      d.row = e.at("row").get<int>();
      d.strength = e.at("strength").get<double>();
      d.evidence = e.at("evidence").get<std::string>();
      iso.decisions.push_back(d);
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("result store: run " + std::to_string(run_index) + " isolation_decisions: " + e.what());
  }
  return iso;
}

std::vector<Value> ToValues(const RunRecord& r) {
  std::vector<Value> v;
  auto I = [&](int64_t x) { v.push_back({ColType::kInt, x, NAN, ""}); };
  auto D = [&](double x) { v.push_back({ColType::kReal, 0, x, ""}); };
  auto S = [&](const std::string& x) { v.push_back({ColType::kText, 0, NAN, x}); };
  I(static_cast<int64_t>(r.run_index));
  S(r.group);
  I(static_cast<int64_t>(r.seed));
  S(ToString(r.status));
  S(r.reason);
  S(r.mission_kind);
  S(r.fault_type);
  S(r.fault_wheel);
  D(r.fault_onset_s);
  D(r.fault_magnitude);
  I(r.completed);
  D(r.mission_time_s);
  D(r.health_min);
  D(r.health_min_time_s);
  D(r.health_min_after_onset);
  for (int a = 0; a < kResidualCount; ++a)
    for (int k = 0; k < 2; ++k) {
      const DetectionRecord& d = r.detection[a][k];
      D(d.first_alarm_s);
      D(d.alarms.delay_s);
      I(d.alarms.alarm_before_onset);
      D(d.at_risk_s);
      I(d.detected);
    }
  for (const IsolationDecision* d : {&r.isolation.Final(), &r.isolation.First()}) {
    S(d->fault);
    S(d->wheel >= 0 ? WheelName(d->wheel) : "");
    S(d->side >= 0 ? SideName(d->side) : "");
    D(d->time_s);
  }
  I(r.isolation.Revisions());
  S(DecisionsJson(r.isolation).dump());
  I(r.steps);
  I(r.rhs_evals);
  I(r.jac_evals);
  D(r.wall_s);
  D(r.simulated_s);
  S(nlohmann::json(r.sampled).dump());
  S(RocJson(r).dump());
  S(r.config_yaml);
  return v;
}

RunRecord FromStatement(sqlite3_stmt* st) {
  int c = 0;
  auto I = [&]() { return static_cast<int64_t>(sqlite3_column_int64(st, c++)); };
  auto D = [&]() {
    const double x = sqlite3_column_type(st, c) == SQLITE_NULL ? NAN : sqlite3_column_double(st, c);
    ++c;
    return x;
  };
  auto S = [&]() {
    const unsigned char* t = sqlite3_column_text(st, c++);
    return t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
  };
  RunRecord r;
  r.run_index = static_cast<uint64_t>(I());
  r.group = S();
  r.seed = static_cast<uint64_t>(I());
  r.status = ParseRunStatus(S(), "result store: run " + std::to_string(r.run_index) + " status");
  r.reason = S();
  r.mission_kind = S();
  r.fault_type = S();
  r.fault_wheel = S();
  r.fault_onset_s = D();
  r.fault_magnitude = D();
  r.completed = I() != 0;
  r.mission_time_s = D();
  r.health_min = D();
  r.health_min_time_s = D();
  r.health_min_after_onset = D();
  for (int a = 0; a < kResidualCount; ++a)
    for (int k = 0; k < 2; ++k) {
      DetectionRecord& d = r.detection[a][k];
      d.first_alarm_s = D();
      d.alarms.fault_present = r.fault_type != "none";
      d.alarms.delay_s = D();
      d.alarms.alarm_before_onset = I() != 0;
      d.at_risk_s = D();
      d.detected = I() != 0;
    }
  c += 9;  // the final and first decisions' scalar columns and the revision count: derived
  r.isolation = DecisionsFromJson(S(), r.run_index);
  r.steps = I();
  r.rhs_evals = I();
  r.jac_evals = I();
  r.wall_s = D();
  r.simulated_s = D();
  const std::string sampled = S();
  if (!sampled.empty()) r.sampled = nlohmann::json::parse(sampled).get<std::map<std::string, std::string>>();
  RocFromJson(S(), r);
  r.config_yaml = S();
  return r;
}

std::string ColumnList() {
  std::string s;
  for (const Column& c : RunColumns()) s += (s.empty() ? "" : ", ") + c.name;
  return s;
}

class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st_, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db) + " in: " + sql);
  }
  ~Statement() { sqlite3_finalize(st_); }
  sqlite3_stmt* get() { return st_; }
  // SQLITE_ROW or SQLITE_DONE; throws on error.
  int Step() {
    const int rc = sqlite3_step(st_);
    if (rc != SQLITE_ROW && rc != SQLITE_DONE)
      throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db_));
    return rc;
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* st_ = nullptr;
};

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

}  // namespace

ResultStore::ResultStore(const std::string& path) : path_(path) {
  if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("cannot open result store " + path + ": " + msg);
  }
  sqlite3_busy_timeout(db_, 10000);
  Exec("PRAGMA journal_mode=WAL");
  Exec("PRAGMA synchronous=NORMAL");
  Exec("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT)");
  std::string cols;
  for (const Column& c : RunColumns()) {
    cols += (cols.empty() ? "" : ", ") + c.name + " " +
            (c.type == ColType::kInt ? "INTEGER" : c.type == ColType::kReal ? "REAL" : "TEXT");
    if (c.name == "run_index") cols += " PRIMARY KEY";
  }
  Exec("CREATE TABLE IF NOT EXISTS runs (" + cols + ")");
  const std::string version = GetMeta("schema_version");
  if (version.empty()) SetMeta("schema_version", kSchemaVersion);
  else if (version != kSchemaVersion)
    throw std::invalid_argument(path + ": result store schema " + version + ", this build reads " +
                                kSchemaVersion +
                                " (schema 5 stores every isolation decision, which an older store does not "
                                "have and cannot be recomputed from it: run the study again into a new "
                                "--out directory)");
}

ResultStore::~ResultStore() {
  if (db_) sqlite3_close(db_);
}

void ResultStore::Exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw std::runtime_error("result store " + path_ + ": " + msg);
  }
}

void ResultStore::SetMeta(const std::string& key, const std::string& value) {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement st(db_, "INSERT OR REPLACE INTO meta (key, value) VALUES (?, ?)");
  sqlite3_bind_text(st.get(), 1, key.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(st.get(), 2, value.c_str(), -1, SQLITE_TRANSIENT);
  st.Step();
}

std::string ResultStore::GetMeta(const std::string& key) const {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement st(db_, "SELECT value FROM meta WHERE key = ?");
  sqlite3_bind_text(st.get(), 1, key.c_str(), -1, SQLITE_TRANSIENT);
  if (st.Step() != SQLITE_ROW) return "";
  const unsigned char* t = sqlite3_column_text(st.get(), 0);
  return t ? reinterpret_cast<const char*>(t) : "";
}

void ResultStore::Insert(const RunRecord& record) {
  const std::vector<Value> values = ToValues(record);
  std::string marks;
  for (size_t i = 0; i < values.size(); ++i) marks += i ? ", ?" : "?";
  std::lock_guard<std::mutex> lock(mutex_);
  Statement st(db_, "INSERT INTO runs (" + ColumnList() + ") VALUES (" + marks + ")");
  for (size_t i = 0; i < values.size(); ++i) {
    const int p = static_cast<int>(i) + 1;
    const Value& v = values[i];
    if (v.type == ColType::kInt) sqlite3_bind_int64(st.get(), p, v.i);
    else if (v.type == ColType::kText) sqlite3_bind_text(st.get(), p, v.s.c_str(), -1, SQLITE_TRANSIENT);
    else if (std::isnan(v.d)) sqlite3_bind_null(st.get(), p);
    else sqlite3_bind_double(st.get(), p, v.d);
  }
  try {
    st.Step();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("result store " + path_ + ": cannot store run " +
                             std::to_string(record.run_index) + ": " + e.what());
  }
}

std::set<uint64_t> ResultStore::StoredIndices() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement st(db_, "SELECT run_index FROM runs");
  std::set<uint64_t> out;
  while (st.Step() == SQLITE_ROW) out.insert(static_cast<uint64_t>(sqlite3_column_int64(st.get(), 0)));
  return out;
}

long ResultStore::Count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement st(db_, "SELECT COUNT(*) FROM runs");
  st.Step();
  return static_cast<long>(sqlite3_column_int64(st.get(), 0));
}

std::vector<RunRecord> ResultStore::LoadAll() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement st(db_, "SELECT " + ColumnList() + " FROM runs ORDER BY run_index");
  std::vector<RunRecord> out;
  while (st.Step() == SQLITE_ROW) out.push_back(FromStatement(st.get()));
  return out;
}

RunRecord ResultStore::Load(uint64_t run_index) const {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement st(db_, "SELECT " + ColumnList() + " FROM runs WHERE run_index = ?");
  sqlite3_bind_int64(st.get(), 1, static_cast<int64_t>(run_index));
  if (st.Step() != SQLITE_ROW)
    throw std::invalid_argument("run " + std::to_string(run_index) + " is not in " + path_);
  return FromStatement(st.get());
}

long ResultStore::MergeShard(const std::string& shard_path) {
  long copied = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const long before = [&] {
      Statement st(db_, "SELECT COUNT(*) FROM runs");
      st.Step();
      return static_cast<long>(sqlite3_column_int64(st.get(), 0));
    }();
    {
      Statement at(db_, "ATTACH DATABASE ? AS shard");
      sqlite3_bind_text(at.get(), 1, shard_path.c_str(), -1, SQLITE_TRANSIENT);
      at.Step();
    }
    try {
      Exec("INSERT OR IGNORE INTO runs (" + ColumnList() + ") SELECT " + ColumnList() +
           " FROM shard.runs");
    } catch (...) {
      Exec("DETACH DATABASE shard");
      throw;
    }
    Exec("DETACH DATABASE shard");
    Statement st(db_, "SELECT COUNT(*) FROM runs");
    st.Step();
    copied = static_cast<long>(sqlite3_column_int64(st.get(), 0)) - before;
  }
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(shard_path + suffix);
  return copied;
}

void ResultStore::ExportCsv(const std::string& path) const {
  std::ostringstream os;
  const auto& cols = RunColumns();
  std::vector<int> keep;
  for (size_t i = 0; i < cols.size(); ++i)
    if (cols[i].name != "roc" && cols[i].name != "config_yaml") keep.push_back(static_cast<int>(i));
  for (size_t j = 0; j < keep.size(); ++j) os << (j ? "," : "") << cols[keep[j]].name;
  os << "\n";
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Statement st(db_, "SELECT " + ColumnList() + " FROM runs ORDER BY run_index");
    while (st.Step() == SQLITE_ROW) {
      for (size_t j = 0; j < keep.size(); ++j) {
        const int c = keep[j];
        if (j) os << ",";
        if (sqlite3_column_type(st.get(), c) == SQLITE_NULL) continue;
        if (cols[c].type == ColType::kReal) {
          char buf[32];
          std::snprintf(buf, sizeof buf, "%.9g", sqlite3_column_double(st.get(), c));
          os << buf;
        } else if (cols[c].name == "run_index" || cols[c].name == "seed") {
          // Stored as the int64 of the same bits (ToValues): run indices and seeds are unsigned.
          os << static_cast<uint64_t>(sqlite3_column_int64(st.get(), c));
        } else {
          const unsigned char* t = sqlite3_column_text(st.get(), c);
          os << CsvField(t ? reinterpret_cast<const char*>(t) : "");
        }
      }
      os << "\n";
    }
  }
  WriteFileAtomically(path, os.str());
}

}  // namespace roverhm
