// FieldTable: the one description of a configuration object's YAML keys, from which its reader,
// writer, key list and range checks all follow.
//
// A Field<T> is one key of an object T: its dotted path below the object ("vitals.sigma_accel"),
// its documentation (type, unit, range, meaning: a row of docs/config_keys.md), and
//   read   the key from a YAML section into the object, with the range checked by YamlMap
//          (file:line:col in the message); an absent key leaves the value untouched;
//   write  the YAML text after "key:" (" 1.5", or a block starting with "\n");
//   check  the value already in the object against the same range (Validate() of a struct whose
//          fields are in a table: a value set in code, e.g. by calibration, meets the range a
//          file would have to meet).
// Each struct's table is declared next to the struct (core/monitor/vitals.h: VitalFields(), ...);
// a containing object nests it under a prefix (NestFields), so the run configuration
// (mission/run_config.cc) is an assembly of section tables.
//
// Walkers (all in table order):
//   ReadFields   sections (dotted prefixes) opened once, every key read in table order — so a
//                key that resets its section (mission.kind, rover.preset, preset) must come
//                before the keys it resets — then every section rejects the keys it did not read.
//   WriteFields  nested YAML, block style except the sections in `flow` ({key: value, ...}).
//   KeysOf       the documentation rows.
//   CheckFields  every field's check (throws std::invalid_argument "<prefix>.<path> = v is
//                invalid (allowed: <range>)").
//   ApplyKey     one key set from a scalar text, exactly as a file naming only that key would set
//                it ("faults[0].onset_s": item 0 of a list field; the Monte Carlo vary keys).
//
// Old spellings: Renamed(old_path, field) reads the old key into the field's object with a
// warning that names the new key (config_key.h); it is neither written nor listed as a key.
#pragma once

#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/config/config_key.h"
#include "core/config/number_text.h"
#include "core/config/validation.h"
#include "core/config/yaml_reader.h"
#include "core/guidance/angles.h"

namespace roverhm {

// The values a number key accepts: finite, ≥ min (> min if min_exclusive), ≤ max.
struct ValueRange {
  double min = -1e300, max = 1e300;
  bool min_exclusive = false;
  bool Contains(double v) const {
    return std::isfinite(v) && (min_exclusive ? v > min : v >= min) && v <= max;
  }
};
inline constexpr ValueRange kAnyFinite{};
inline constexpr ValueRange kNonNegative{0, 1e300, false};
constexpr ValueRange Between(double lo, double hi, bool lo_exclusive = false) { return {lo, hi, lo_exclusive}; }
// "> 0, <= 100", ">= 0", "finite".
std::string RangeText(const ValueRange& r);
// "a|b|c".
std::string JoinText(const std::vector<std::string>& parts, const char* separator);
// "a.b.c" → {"a", "b", "c"}.
std::vector<std::string> SplitPath(const std::string& path);

template <class T>
struct Field {
  std::string path, type, unit, range, doc;
  // Reads `key` of `section` into the object (absent key: value untouched).
  std::function<void(YamlMap& section, const std::string& key, T& obj)> read;
  // YAML text after "key:"; nullopt: nothing is written (absent optional value, old spelling).
  std::function<std::optional<std::string>(const T& obj, int indent)> write;
  // Throws std::invalid_argument naming "<prefix>.<path>" when the value is out of range.
  std::function<void(const T& obj, const std::string& prefix)> check;
  // A list of mappings or tuples: the keys of one item (rows "<path>[].<key>"), and how one item
  // key is read into item `index` of the object's list (ApplyKey "<path>[index].<key>").
  std::function<std::vector<ConfigKey>()> item_keys;
  std::function<void(YamlMap& item, const std::string& key, long index, T& obj)> read_item;
  // Non-empty: this path is an old spelling of that key (read with a warning; not documented).
  RenamedKey renamed;
  bool scalar = true;  // one value (not a list or a mapping)
};
template <class T>
using FieldTable = std::vector<Field<T>>;

// --- makers. Get is a generic lambda [](auto& obj) -> auto& { return obj.member; }, so one
// accessor serves the reader (T&) and the writer and checks (const T&).

// `unit`: SI (or the unit in the key's name), "1" for a dimensionless number.
template <class T, class Get>
Field<T> Number(std::string path, Get get, std::string unit, ValueRange r, std::string doc) {
  if (unit.empty() || doc.empty())
    throw std::logic_error("Number field " + path + ": give its unit (\"1\" if dimensionless) and its meaning");
  Field<T> f;
  f.path = std::move(path);
  f.type = "number";
  f.unit = std::move(unit);
  f.range = RangeText(r);
  f.doc = std::move(doc);
  f.read = [get, r](YamlMap& m, const std::string& key, T& o) {
    m.Read(key, get(o), r.min, r.max, r.min_exclusive);
  };
  f.write = [get](const T& o, int) { return std::optional<std::string>(" " + RoundTripText(get(o))); };
  f.check = [get, r, p = f.path](const T& o, const std::string& prefix) {
    if (!r.Contains(get(o))) ThrowInvalidField(prefix, p, get(o), RangeText(r));
  };
  return f;
}

// A number in degrees in the file (range in degrees), radians in the struct.
template <class T, class Get>
Field<T> Degrees(std::string path, Get get_rad, ValueRange r_deg, std::string doc) {
  Field<T> f;
  f.path = std::move(path);
  f.type = "number";
  f.unit = "deg";
  f.range = RangeText(r_deg);
  f.doc = std::move(doc);
  f.read = [get_rad, r_deg](YamlMap& m, const std::string& key, T& o) {
    if (!m.Has(key)) return;
    double deg = 0.0;
    m.Read(key, deg, r_deg.min, r_deg.max, r_deg.min_exclusive);
    get_rad(o) = DegToRad(deg);
  };
  f.write = [get_rad](const T& o, int) {
    return std::optional<std::string>(" " + RoundTripText(RadToDeg(get_rad(o))));
  };
  f.check = [get_rad, r_deg, p = f.path](const T& o, const std::string& prefix) {
    const double deg = RadToDeg(get_rad(o));
    if (!r_deg.Contains(deg)) ThrowInvalidField(prefix, p, deg, RangeText(r_deg));
  };
  return f;
}

template <class T, class Get>
Field<T> Integer(std::string path, Get get, long min, long max, std::string doc) {
  Field<T> f;
  f.path = std::move(path);
  f.type = "integer";
  f.range = ">= " + std::to_string(min) + ", <= " + std::to_string(max);
  f.doc = std::move(doc);
  f.read = [get, min, max](YamlMap& m, const std::string& key, T& o) {
    long v = static_cast<long>(get(o));
    m.Read(key, v, min, max);
    get(o) = static_cast<std::remove_reference_t<decltype(get(o))>>(v);
  };
  f.write = [get](const T& o, int) { return std::optional<std::string>(" " + std::to_string(get(o))); };
  f.check = [get, min, max, p = f.path, range = f.range](const T& o, const std::string& prefix) {
    const long v = static_cast<long>(get(o));
    if (v < min || v > max) ThrowInvalidField(prefix, p, static_cast<double>(v), range);
  };
  return f;
}

// Seeds and indices: 0 … 2^64 − 1, written as exact decimal integers.
template <class T, class Get>
Field<T> Seed(std::string path, Get get, std::string doc) {
  Field<T> f;
  f.path = std::move(path);
  f.type = "integer";
  f.range = "0 .. 2^64-1";
  f.doc = std::move(doc);
  f.read = [get](YamlMap& m, const std::string& key, T& o) { m.Read(key, get(o)); };
  f.write = [get](const T& o, int) { return std::optional<std::string>(" " + std::to_string(get(o))); };
  return f;
}

template <class T, class Get>
Field<T> Flag(std::string path, Get get, std::string doc) {
  Field<T> f;
  f.path = std::move(path);
  f.type = "true|false";
  f.doc = std::move(doc);
  f.read = [get](YamlMap& m, const std::string& key, T& o) { m.Read(key, get(o)); };
  f.write = [get](const T& o, int) { return std::optional<std::string>(get(o) ? " true" : " false"); };
  return f;
}

// A two-valued choice held as a bool: the text `yes` reads as true, `no` as false.
template <class T, class Get>
Field<T> BoolChoice(std::string path, Get get, std::string yes, std::string no, std::string doc) {
  Field<T> f;
  f.path = std::move(path);
  f.type = yes + "|" + no;
  f.doc = std::move(doc);
  f.read = [get, yes, no](YamlMap& m, const std::string& key, T& o) {
    std::string s = get(o) ? yes : no;
    m.Read(key, s, {yes, no});
    get(o) = s == yes;
  };
  f.write = [get, yes, no](const T& o, int) { return std::optional<std::string>(" " + (get(o) ? yes : no)); };
  return f;
}

// An enumeration written by ToString(value) and parsed by `parse(text, key)`.
template <class T, class Get, class Parse>
Field<T> Choice(std::string path, Get get, std::vector<std::string> allowed, Parse parse, std::string doc) {
  Field<T> f;
  f.path = path;
  f.type = JoinText(allowed, "|");
  f.doc = std::move(doc);
  f.read = [get, allowed, parse](YamlMap& m, const std::string& key, T& o) {
    std::string s = ToString(get(o));
    m.Read(key, s, allowed);
    get(o) = parse(s, m.path().empty() ? key : m.path() + "." + key);
  };
  f.write = [get](const T& o, int) { return std::optional<std::string>(std::string(" ") + ToString(get(o))); };
  return f;
}

template <class T>
Field<T> Custom(std::string path, std::string type, std::string unit, std::string range, std::string doc,
                std::function<void(YamlMap&, const std::string&, T&)> read,
                std::function<std::optional<std::string>(const T&, int)> write) {
  Field<T> f;
  f.path = std::move(path);
  f.type = std::move(type);
  f.unit = std::move(unit);
  f.range = std::move(range);
  f.doc = std::move(doc);
  f.read = std::move(read);
  f.write = std::move(write);
  return f;
}

// `old_path` as an old spelling of `target` (same last path component: the target's reader
// reads it from the old section). `note`: what else changed, for the warning.
template <class T>
Field<T> Renamed(std::string old_path, const Field<T>& target, std::string note = "") {
  Field<T> f;
  f.path = std::move(old_path);
  f.type = target.type;
  f.unit = target.unit;
  f.range = target.range;
  f.doc = target.doc;
  f.scalar = target.scalar;
  f.renamed = RenamedKey{f.path, target.path, std::move(note)};
  f.read = [read = target.read, renamed = f.renamed](YamlMap& m, const std::string& key, T& o) {
    if (!m.Has(key)) return;
    WarnRenamedKey(m.WhereKey(key), renamed);
    read(m, key, o);
  };
  f.write = [](const T&, int) { return std::optional<std::string>(); };
  return f;
}

// Appends the fields of `sub` (a table of the object get(T&)) below `prefix`.
template <class T, class U, class Get>
void NestFields(FieldTable<T>& out, const std::string& prefix, Get get, const FieldTable<U>& sub) {
  const auto join = [&prefix](const std::string& p) { return prefix.empty() ? p : prefix + "." + p; };
  for (const Field<U>& f : sub) {
    Field<T> g;
    g.path = join(f.path);
    g.type = f.type;
    g.unit = f.unit;
    g.range = f.range;
    g.doc = f.doc;
    g.scalar = f.scalar;
    if (!f.renamed.old_key.empty())
      g.renamed = RenamedKey{join(f.renamed.old_key), join(f.renamed.new_key), f.renamed.note};
    if (f.read) g.read = [r = f.read, get](YamlMap& m, const std::string& k, T& o) { r(m, k, get(o)); };
    if (f.write) g.write = [w = f.write, get](const T& o, int indent) { return w(get(o), indent); };
    if (f.check)
      g.check = [c = f.check, get, prefix](const T& o, const std::string& p) {
        c(get(o), p.empty() ? prefix : (prefix.empty() ? p : p + "." + prefix));
      };
    if (f.item_keys)
      g.item_keys = [k = f.item_keys, join] {
        std::vector<ConfigKey> keys = k();
        for (ConfigKey& key : keys) key.path = join(key.path);
        return keys;
      };
    if (f.read_item)
      g.read_item = [r = f.read_item, get](YamlMap& m, const std::string& k, long i, T& o) { r(m, k, i, get(o)); };
    out.push_back(std::move(g));
  }
}

// --- walkers

template <class T>
void ReadFields(const FieldTable<T>& table, YamlMap& root, T& obj) {
  std::map<std::string, YamlMap> sections;
  std::vector<std::string> opened;
  std::function<YamlMap&(const std::string&)> section = [&](const std::string& prefix) -> YamlMap& {
    if (prefix.empty()) return root;
    auto it = sections.find(prefix);
    if (it != sections.end()) return it->second;
    const size_t dot = prefix.rfind('.');
    YamlMap& parent = section(dot == std::string::npos ? "" : prefix.substr(0, dot));
    opened.push_back(prefix);
    return sections.emplace(prefix, parent.Child(dot == std::string::npos ? prefix : prefix.substr(dot + 1)))
        .first->second;
  };
  for (const Field<T>& f : table) {
    const size_t dot = f.path.rfind('.');
    YamlMap& m = section(dot == std::string::npos ? "" : f.path.substr(0, dot));
    f.read(m, dot == std::string::npos ? f.path : f.path.substr(dot + 1), obj);
  }
  for (auto it = opened.rbegin(); it != opened.rend(); ++it) sections.at(*it).Finish();
  root.Finish();
}

template <class T>
std::string WriteFields(const FieldTable<T>& table, const T& obj, const std::set<std::string>& flow,
                        int base_indent) {
  std::ostringstream y;
  std::vector<std::string> open;    // components of the open sections
  std::vector<bool> first_in_flow;  // per open section inside a flow: nothing written yet
  int flow_depth = -1;              // index in `open` of the outermost flow section, -1: none
  auto indent = [&](size_t depth) { return std::string(base_indent + 2 * depth, ' '); };
  auto close_to = [&](size_t depth) {
    while (open.size() > depth) {
      if (flow_depth >= 0 && static_cast<int>(open.size()) > flow_depth) y << "}";
      if (flow_depth >= 0 && static_cast<int>(open.size()) == flow_depth + 1) {
        y << "\n";
        flow_depth = -1;
      }
      open.pop_back();
      first_in_flow.pop_back();
    }
  };
  auto key_prefix = [&](const std::string& name) {
    if (flow_depth >= 0) {
      y << (first_in_flow.back() ? "" : ", ") << name << ":";
      first_in_flow.back() = false;
    } else {
      y << indent(open.size()) << name << ":";
    }
  };
  for (const Field<T>& f : table) {
    std::vector<std::string> parts = SplitPath(f.path);
    const std::optional<std::string> text = f.write(obj, base_indent + 2 * static_cast<int>(parts.size() - 1));
    if (!text) continue;
    const std::string key = parts.back();
    parts.pop_back();
    size_t common = 0;
    while (common < open.size() && common < parts.size() && open[common] == parts[common]) ++common;
    close_to(common);
    for (size_t i = common; i < parts.size(); ++i) {
      std::string prefix;
      for (size_t j = 0; j <= i; ++j) prefix += (j ? "." : "") + parts[j];
      key_prefix(parts[i]);
      if (flow_depth < 0 && flow.count(prefix)) flow_depth = static_cast<int>(open.size());
      y << (flow_depth >= 0 ? " {" : "\n");
      open.push_back(parts[i]);
      first_in_flow.push_back(true);
    }
    key_prefix(key);
    y << *text << (flow_depth >= 0 ? "" : "\n");
  }
  close_to(0);
  return y.str();
}

// The documentation rows of `table` (old spellings left out), defaults as written for
// `defaults`; a list's item keys follow its own row.
template <class T>
std::vector<ConfigKey> KeysOf(const FieldTable<T>& table, const T& defaults, const std::string& prefix = "") {
  std::vector<ConfigKey> keys;
  for (const Field<T>& f : table) {
    if (!f.renamed.old_key.empty()) continue;
    const std::optional<std::string> d = f.write(defaults, 0);
    keys.push_back({prefix + f.path, f.type, f.unit, f.range, d ? d->substr(d->front() == ' ' ? 1 : 0) : "", f.doc});
    if (f.item_keys)
      for (ConfigKey k : f.item_keys()) {
        k.path = prefix + k.path;
        keys.push_back(std::move(k));
      }
  }
  return keys;
}

// The old spellings of `table` (Renamed fields).
template <class T>
std::vector<RenamedKey> RenamedKeysOf(const FieldTable<T>& table) {
  std::vector<RenamedKey> out;
  for (const Field<T>& f : table)
    if (!f.renamed.old_key.empty()) out.push_back(f.renamed);
  return out;
}

template <class T>
void CheckFields(const FieldTable<T>& table, const T& obj, const std::string& prefix) {
  for (const Field<T>& f : table)
    if (f.check) f.check(obj, prefix);
}

// A key of a table by its path: "a.b.c", or "list[i].key" for item key `key` of item i of the
// list field "list" (i ≥ 0, or −1 for the last item).
template <class T>
struct KeyTarget {
  const Field<T>* field = nullptr;  // the key's field, or the list's field for an item key
  std::string section, key;         // "a.b" and "c"; for an item key: "list[i]" and "key"
  bool item = false;
  long index = 0;
  ConfigKey doc;                    // the key's row (the item row for an item key)
};

// nullopt when `path` names no scalar key of the table (nor an item key of a list field).
template <class T>
std::optional<KeyTarget<T>> FindKey(const FieldTable<T>& table, const std::string& path) {
  KeyTarget<T> t;
  const size_t bracket = path.find('[');
  if (bracket == std::string::npos) {
    for (const Field<T>& f : table) {
      if (f.path != path || !f.scalar || !f.read) continue;
      t.field = &f;
      const size_t dot = path.rfind('.');
      t.section = dot == std::string::npos ? "" : path.substr(0, dot);
      t.key = dot == std::string::npos ? path : path.substr(dot + 1);
      t.doc = {f.path, f.type, f.unit, f.range, "", f.doc};
      return t;
    }
    return std::nullopt;
  }
  const size_t close = path.find(']', bracket);
  if (close == std::string::npos || close + 1 >= path.size() || path[close + 1] != '.') return std::nullopt;
  const std::string list = path.substr(0, bracket), index = path.substr(bracket + 1, close - bracket - 1);
  if (index == "-1") {
    t.index = -1;
  } else {
    const std::optional<uint64_t> i = ParseUint64(index);
    if (!i || *i > 1000000) return std::nullopt;
    t.index = static_cast<long>(*i);
  }
  t.key = path.substr(close + 2);
  for (const Field<T>& f : table) {
    if (f.path != list || !f.read_item || !f.item_keys) continue;
    for (const ConfigKey& k : f.item_keys())
      if (k.path == list + "[]." + t.key) {
        t.field = &f;
        t.section = path.substr(0, close + 1);
        t.item = true;
        t.doc = k;
        t.doc.path = path;
        return t;
      }
  }
  return std::nullopt;
}

// Sets the key `t` of obj from the YAML scalar text `value`, as a file that names only this key
// would (same parsing, range check and section reset). `source` names the value in messages
// ("study.yaml:12:5"). Throws ConfigError.
template <class T>
void ApplyKey(const KeyTarget<T>& t, const std::string& value, const std::string& source, T& obj) {
  YAML::Node node(YAML::NodeType::Map);
  node[t.key] = value;
  YamlMap m(node, source, t.section);
  if (t.item) {
    t.field->read_item(m, t.key, t.index, obj);
  } else {
    t.field->read(m, t.key, obj);
  }
}

}  // namespace roverhm
