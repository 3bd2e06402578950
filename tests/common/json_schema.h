#pragma once
/// \file json_schema.h
/// \brief A small JSON Schema validator for tests: the subset docs/voxnav-summary.schema.json
///        uses (draft 2020-12 keywords): type (a name or a list), enum, const, properties,
///        required, additionalProperties (false or a schema), items (one schema), minItems,
///        maxItems, minimum, oneOf, and $ref to "#/$defs/NAME". Any other keyword is refused,
///        so that a schema cannot rely on a check that is silently skipped.

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace voxnav::test {

class JsonSchema {
 public:
  explicit JsonSchema(nlohmann::json schema) : root_(std::move(schema)) {}

  /// The problems of `doc` against the schema, one line each with the JSON pointer of the
  /// value ("/outputs/0/kind: ..."); empty when it is valid.
  [[nodiscard]] std::vector<std::string> validate(const nlohmann::json& doc) const {
    std::vector<std::string> errors;
    check(root_, doc, "", errors);
    return errors;
  }

  /// The errors joined by newlines (for test messages).
  [[nodiscard]] std::string explain(const nlohmann::json& doc) const {
    std::string s;
    for (const std::string& e : validate(doc)) s += e + "\n";
    return s;
  }

 private:
  nlohmann::json root_;

  static bool hasType(const nlohmann::json& v, const std::string& t) {
    if (t == "object") return v.is_object();
    if (t == "array") return v.is_array();
    if (t == "string") return v.is_string();
    if (t == "boolean") return v.is_boolean();
    if (t == "null") return v.is_null();
    if (t == "number") return v.is_number();
    if (t == "integer") return v.is_number_integer();
    throw std::invalid_argument("JsonSchema: unknown type '" + t + "'");
  }

  const nlohmann::json& resolve(const std::string& ref) const {
    const std::string prefix = "#/$defs/";
    if (ref.rfind(prefix, 0) != 0) throw std::invalid_argument("JsonSchema: unsupported $ref '" + ref + "'");
    const nlohmann::json& defs = root_.at("$defs");
    const auto it = defs.find(ref.substr(prefix.size()));
    if (it == defs.end()) throw std::invalid_argument("JsonSchema: no definition for '" + ref + "'");
    return *it;
  }

  void check(const nlohmann::json& s, const nlohmann::json& v, const std::string& at, std::vector<std::string>& errors) const {
    if (s.is_boolean()) {
      if (!s.get<bool>()) errors.push_back(at + ": not allowed here");
      return;
    }
    static const std::vector<std::string> known = {"$schema", "$id", "$defs", "$ref", "title", "description", "type",
                                                   "enum", "const", "properties", "required", "additionalProperties",
                                                   "items", "minItems", "maxItems", "minimum", "oneOf", "$comment"};
    for (const auto& [key, value] : s.items()) {
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        throw std::invalid_argument("JsonSchema: keyword '" + key + "' at " + at + " is not supported");
      }
    }
    if (s.contains("$ref")) check(resolve(s["$ref"].get<std::string>()), v, at, errors);
    if (s.contains("type")) {
      const nlohmann::json& t = s["type"];
      bool ok = false;
      if (t.is_string()) ok = hasType(v, t.get<std::string>());
      for (const auto& one : t.is_array() ? t : nlohmann::json::array()) ok = ok || hasType(v, one.get<std::string>());
      if (!ok) {
        errors.push_back(at + ": expected type " + t.dump() + ", got " + v.dump().substr(0, 80));
        return;  // the checks below assume the type
      }
    }
    if (s.contains("enum") && std::find(s["enum"].begin(), s["enum"].end(), v) == s["enum"].end()) {
      errors.push_back(at + ": " + v.dump() + " is not one of " + s["enum"].dump());
    }
    if (s.contains("const") && v != s["const"]) errors.push_back(at + ": expected " + s["const"].dump() + ", got " + v.dump());
    if (s.contains("minimum") && v.is_number() && v.get<double>() < s["minimum"].get<double>()) {
      errors.push_back(at + ": " + v.dump() + " is below the minimum " + s["minimum"].dump());
    }
    if (v.is_object()) {
      for (const auto& r : s.value("required", nlohmann::json::array())) {
        if (!v.contains(r.get<std::string>())) errors.push_back(at + ": the key \"" + r.get<std::string>() + "\" is missing");
      }
      const nlohmann::json props = s.value("properties", nlohmann::json::object());
      for (const auto& [key, value] : v.items()) {
        const std::string here = at + "/" + key;
        if (props.contains(key)) {
          check(props[key], value, here, errors);
        } else if (s.contains("additionalProperties")) {
          const nlohmann::json& extra = s["additionalProperties"];
          if (extra.is_boolean() && !extra.get<bool>()) {
            errors.push_back(here + ": the key is not in the schema");
          } else {
            check(extra, value, here, errors);
          }
        }
      }
    }
    if (v.is_array()) {
      if (s.contains("minItems") && v.size() < s["minItems"].get<std::size_t>()) errors.push_back(at + ": fewer than " + s["minItems"].dump() + " items");
      if (s.contains("maxItems") && v.size() > s["maxItems"].get<std::size_t>()) errors.push_back(at + ": more than " + s["maxItems"].dump() + " items");
      if (s.contains("items")) {
        for (std::size_t i = 0; i < v.size(); ++i) check(s["items"], v[i], at + "/" + std::to_string(i), errors);
      }
    }
    if (s.contains("oneOf")) {
      std::size_t matched = 0;
      std::string why;
      for (std::size_t k = 0; k < s["oneOf"].size(); ++k) {
        std::vector<std::string> branch;
        check(s["oneOf"][k], v, at, branch);
        if (branch.empty()) {
          ++matched;
        } else if (why.empty() || branch.size() < static_cast<std::size_t>(std::count(why.begin(), why.end(), '\n') + 1)) {
          why.clear();  // the closest branch explains best
          for (const std::string& e : branch) why += (why.empty() ? "" : "\n") + e;
        }
      }
      if (matched != 1) errors.push_back(at + ": matches " + std::to_string(matched) + " of the oneOf branches, not 1" + (matched == 0 ? "; closest:\n" + why : ""));
    }
  }
};

#ifdef VOXNAV_SUMMARY_SCHEMA
/// docs/voxnav-summary.schema.json, read once (the CLI tests define its path).
inline const JsonSchema& voxnavSummarySchema() {
  static const JsonSchema schema = [] {
    std::ifstream in(VOXNAV_SUMMARY_SCHEMA);
    return JsonSchema(nlohmann::json::parse(in));
  }();
  return schema;
}
#endif

}  // namespace voxnav::test
