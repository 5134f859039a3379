#include "core/config/yaml_reader.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/config/number_text.h"

namespace roverhm {

std::string ReadConfigFileText(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw ConfigError(path + ": no such file");
  if (fs::is_directory(st)) throw ConfigError(path + ": is a directory, expected a YAML file");
  if (!fs::is_regular_file(st))
    throw ConfigError(path + ": is not a regular file (a device, FIFO or socket), expected a YAML file");
  const uintmax_t size = fs::file_size(path, ec);
  if (ec) throw ConfigError(path + ": cannot read the file size: " + ec.message());
  if (size > kMaxConfigFileBytes)
    throw ConfigError(path + ": " + std::to_string(size) + " bytes is larger than the limit of " +
                      std::to_string(kMaxConfigFileBytes) + " bytes for a config file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open the file for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ConfigError(path + ": read error");
  return ss.str();
}

YamlMap YamlMap::LoadFile(const std::string& path) {
  return LoadString(ReadConfigFileText(path), path);
}

namespace {

std::string Location(const std::string& source, const YAML::Mark& m) {
  std::ostringstream os;
  os << source;
  if (m.line >= 0) os << ":" << m.line + 1 << ":" << m.column + 1;
  return os.str();
}

// yaml-cpp keeps every pair of a mapping but looks a key up by its first: a repeated key (or
// section) would silently drop the second. Refused, naming both lines. Each collection is
// checked once, by its position in the text, and the walk visits at most `budget` nodes (a
// text of n bytes holds fewer than n of its own): an alias (*a) names its anchor's node again,
// and nested aliases would otherwise make the walk exponential. The anchors themselves come
// first in the text, so their keys are checked before the budget can run out.
void CheckUniqueKeys(const YAML::Node& n, const std::string& source, const std::string& path,
                     std::set<int>& visited, size_t& budget) {
  if (budget == 0) return;
  --budget;
  if ((n.IsMap() || n.IsSequence()) && !visited.insert(n.Mark().pos).second) return;
  if (n.IsMap()) {
    std::map<std::string, YAML::Mark> seen;
    for (const auto& kv : n) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string();
      const std::string dotted = path.empty() ? key : path + "." + key;
      if (kv.first.IsScalar()) {
        const auto [it, fresh] = seen.emplace(key, kv.first.Mark());
        if (!fresh)
          throw ConfigError(Location(source, kv.first.Mark()) + ": " + dotted + ": duplicate key (first at line " +
                            std::to_string(it->second.line + 1) + "); a key may appear once in a mapping");
      }
      CheckUniqueKeys(kv.second, source, dotted, visited, budget);
    }
  } else if (n.IsSequence()) {
    size_t i = 0;
    for (const auto& e : n) CheckUniqueKeys(e, source, path + "[" + std::to_string(i++) + "]", visited, budget);
  }
}

// 1-based line of the marker that starts a second document: a line starting with "---" after
// content (or after a first "---"); 0 when there is none.
int SecondDocumentLine(const std::string& text) {
  std::istringstream in(text);
  bool content = false;
  int line = 0;
  for (std::string l; std::getline(in, l);) {
    ++line;
    const bool marker = l.rfind("---", 0) == 0 && (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
    if (marker && content) return line;
    if (marker) {
      content = true;  // an explicit first document
      continue;
    }
    const size_t c = l.find_first_not_of(" \t\r");
    if (c != std::string::npos && l[c] != '#') content = true;
  }
  return 0;
}

}  // namespace

YamlMap YamlMap::LoadString(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    // Found in the text, not by YAML::LoadAll: that would parse (and allocate) documents that
    // are refused anyway. A "---" at the start of a line is a document marker wherever it is.
    if (const int line = SecondDocumentLine(text); line > 0)
      throw ConfigError(source + ":" + std::to_string(line) + ":1: a second YAML document "
                        "('---'): a config or study file holds one document (its content would be ignored)");
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << source << ":" << e.mark.line + 1 << ":" << e.mark.column + 1 << ": YAML syntax error: "
       << e.msg;
    throw ConfigError(os.str());
  }
  std::set<int> visited;
  size_t budget = 2 * text.size() + 16;
  CheckUniqueKeys(root, source, "", visited, budget);
  if (root.IsDefined() && !root.IsNull() && !root.IsMap())
    throw ConfigError(source + ":1:1: expected a mapping of keys at the top level");
  return YamlMap(root, source, "");
}

YamlMap::YamlMap(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)),
      used_(std::make_shared<std::set<std::string>>()) {}

std::string YamlMap::Dotted(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

std::string YamlMap::Where(const YAML::Node& n) const {
  std::ostringstream os;
  const YAML::Mark m = n.Mark();
  if (m.line >= 0) os << file_ << ":" << m.line + 1 << ":" << m.column + 1;
  else os << file_;
  return os.str();
}

std::string YamlMap::WhereKey(const std::string& dotted) const {
  // Node::reset rebinds a handle; operator= would overwrite the node in the parsed tree.
  YAML::Node n;
  n.reset(node_);
  std::string rest = dotted;
  while (!rest.empty() && n.IsDefined() && n.IsMap()) {
    const size_t dot = rest.find('.');
    std::string part = rest.substr(0, dot);
    rest = dot == std::string::npos ? "" : rest.substr(dot + 1);
    long index = -1;
    const size_t bracket = part.find('[');
    if (bracket != std::string::npos && part.back() == ']') {
      index = std::strtol(part.c_str() + bracket + 1, nullptr, 10);
      part = part.substr(0, bracket);
    }
    const YAML::Node& parent = n;
    YAML::Node child = parent[part];
    if (!child.IsDefined() || child.IsNull()) break;
    if (index >= 0) {
      if (!child.IsSequence() || static_cast<size_t>(index) >= child.size()) {
        n.reset(child);
        break;
      }
      const YAML::Node& list = child;
      child.reset(list[static_cast<size_t>(index)]);
    }
    n.reset(child);
  }
  return Where(n);
}

void YamlMap::Fail(const std::string& key, const std::string& what) const {
  YAML::Node n = (defined() && node_[key]) ? node_[key] : node_;
  throw ConfigError(Where(n) + ": " + Dotted(key) + ": " + what);
}

bool YamlMap::Has(const std::string& key) const {
  used_->insert(key);
  return defined() && node_[key].IsDefined() && !node_[key].IsNull();
}

void YamlMap::Accept(const std::string& key) { used_->insert(key); }

void YamlMap::Read(const std::string& key, double& out, double min, double max,
                   bool min_exclusive) {
  if (!Has(key)) return;
  const YAML::Node n = node_[key];
  double v = 0;
  try {
    if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "not a scalar");
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected a number, got '" + (n.IsScalar() ? n.Scalar() : std::string("<non-scalar>")) + "'");
  }
  if (!std::isfinite(v) || (min_exclusive ? v <= min : v < min) || v > max) {
    std::ostringstream os;
    os << "value " << v << " out of range (allowed: " << (min_exclusive ? "> " : ">= ") << min;
    if (max < 1e300) os << " and <= " << max;
    os << ")";
    Fail(key, os.str());
  }
  out = v;
}

void YamlMap::Read(const std::string& key, long& out, long min, long max) {
  if (!Has(key)) return;
  const YAML::Node n = node_[key];
  long v = 0;
  try {
    v = n.as<long>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected an integer, got '" + (n.IsScalar() ? n.Scalar() : std::string("<non-scalar>")) + "'");
  }
  if (v < min || v > max) {
    std::ostringstream os;
    os << "value " << v << " out of range (allowed: " << min << " .. " << max << ")";
    Fail(key, os.str());
  }
  out = v;
}

void YamlMap::Read(const std::string& key, uint64_t& out) {
  if (!Has(key)) return;
  const YAML::Node n = node_[key];
  const std::optional<uint64_t> v = n.IsScalar() ? ParseUint64(n.Scalar()) : std::nullopt;
  if (!v)
    Fail(key, "expected " + Uint64RangeText() + ", got '" +
                  (n.IsScalar() ? n.Scalar() : std::string("<non-scalar>")) + "'");
  out = *v;
}

void YamlMap::Read(const std::string& key, int& out, int min, int max) {
  long v = out;
  Read(key, v, min, max);
  out = static_cast<int>(v);
}

void YamlMap::Read(const std::string& key, bool& out) {
  if (!Has(key)) return;
  try {
    out = node_[key].as<bool>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected true or false, got '" + node_[key].Scalar() + "'");
  }
}

void YamlMap::Read(const std::string& key, std::string& out,
                   const std::vector<std::string>& allowed) {
  if (!Has(key)) return;
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) Fail(key, "expected a string");
  const std::string v = n.Scalar();
  if (!allowed.empty()) {
    bool ok = false;
    std::string list;
    for (const auto& a : allowed) {
      ok = ok || a == v;
      list += (list.empty() ? "" : "|") + a;
    }
    if (!ok) Fail(key, "unknown value '" + v + "' (allowed: " + list + ")");
  }
  out = v;
}

void YamlMap::Read(const std::string& key, std::vector<double>& out) {
  if (!Has(key)) return;
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) Fail(key, "expected a list of numbers");
  std::vector<double> v;
  for (const auto& e : n) {
    try {
      v.push_back(e.as<double>());
    } catch (const YAML::Exception&) {
      throw ConfigError(Where(e) + ": " + Dotted(key) + ": expected a number in the list");
    }
  }
  out = v;
}

YamlMap YamlMap::Child(const std::string& key) {
  if (!Has(key)) return YamlMap(YAML::Node(), file_, Dotted(key));
  const YAML::Node n = node_[key];
  if (!n.IsMap()) Fail(key, "expected a mapping of keys");
  return YamlMap(n, file_, Dotted(key));
}

YAML::Node YamlMap::Raw(const std::string& key) {
  used_->insert(key);
  return defined() ? node_[key] : YAML::Node();
}

void YamlMap::Finish() const {
  if (!defined()) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    if (used_->count(k)) continue;
    std::string valid;
    for (const auto& u : *used_) valid += (valid.empty() ? "" : ", ") + u;
    throw ConfigError(Where(kv.first) + ": unknown key '" + k + "'" +
                      (path_.empty() ? "" : " in " + path_) + " (valid: " + valid + ")");
  }
}

}  // namespace roverhm
