#include "studies/io/yaml_json.h"

#include <cstdint>
#include <optional>

#include <yaml-cpp/yaml.h>

#include "core/config/number_text.h"

namespace roverhm {

namespace {
nlohmann::json Convert(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      nlohmann::json j = nlohmann::json::object();
      for (const auto& kv : n) j[kv.first.as<std::string>()] = Convert(kv.second);
      return j;
    }
    case YAML::NodeType::Sequence: {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& e : n) j.push_back(Convert(e));
      return j;
    }
    case YAML::NodeType::Scalar: {
      if (n.Tag() == "!") return n.Scalar();  // quoted
      const std::string& s = n.Scalar();
      if (s == "true" || s == "false") return s == "true";
      long long i;
      double d;
      // Seeds and run indices are 0 … 2^64 − 1: exact as unsigned JSON integers, never doubles.
      if (const std::optional<uint64_t> u = ParseUint64(s)) return *u;
      if (YAML::convert<long long>::decode(n, i)) return i;
      if (YAML::convert<double>::decode(n, d)) return d;
      return s;
    }
    default:
      return nullptr;
  }
}
}  // namespace

nlohmann::json YamlToJson(const std::string& yaml_text) { return Convert(YAML::Load(yaml_text)); }

}  // namespace roverhm
