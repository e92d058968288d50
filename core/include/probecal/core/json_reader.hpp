// Helpers for reading JSON documents (calibration files, rig configurations, sweep plans) into
// values with errors that name the file and the JSON path of the offending member, e.g.
// "CAL.json: speeds[0].surfaces.alpha_deg.order: expected an integer".
#pragma once

#include <cmath>
#include <initializer_list>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "probecal/core/error.hpp"
#include "probecal/core/file_io.hpp"

namespace probecal::json_support {

using nlohmann::json;

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  std::unexpected<Error> Fail(const std::string& path, const std::string& what) const {
    return std::unexpected(Error{ErrorCode::kParse, path + ": " + what, source_, 0, -1});
  }

  Result<const json*> Member(const json& obj, const std::string& path, const char* key) const {
    if (!obj.is_object()) return Fail(path, "expected an object");
    const auto it = obj.find(key);
    if (it == obj.end()) return Fail(path, std::string("missing member '") + key + "'");
    return &*it;
  }

  // Number or null (NaN).
  Result<double> Number(const json& obj, const std::string& path, const char* key) const {
    auto m = Member(obj, path, key);
    if (!m) return std::unexpected(m.error());
    if ((*m)->is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!(*m)->is_number()) return Fail(path + "." + key, "expected a number");
    return (*m)->get<double>();
  }

  Result<double> OptionalNumber(const json& obj, const std::string& path, const char* key,
                                double fallback) const {
    if (!obj.is_object() || !obj.contains(key)) return fallback;
    return Number(obj, path, key);
  }

  Result<int> Integer(const json& obj, const std::string& path, const char* key) const {
    auto m = Member(obj, path, key);
    if (!m) return std::unexpected(m.error());
    if (!(*m)->is_number_integer()) return Fail(path + "." + key, "expected an integer");
    return (*m)->get<int>();
  }

  Result<std::string> String(const json& obj, const std::string& path, const char* key) const {
    auto m = Member(obj, path, key);
    if (!m) return std::unexpected(m.error());
    if (!(*m)->is_string()) return Fail(path + "." + key, "expected a string");
    return (*m)->get<std::string>();
  }

  Result<int> OptionalInteger(const json& obj, const std::string& path, const char* key,
                              int fallback) const {
    if (!obj.is_object() || !obj.contains(key)) return fallback;
    return Integer(obj, path, key);
  }

  Result<bool> OptionalBoolean(const json& obj, const std::string& path, const char* key,
                               bool fallback) const {
    if (!obj.is_object() || !obj.contains(key)) return fallback;
    if (!obj[key].is_boolean()) return Fail(path + "." + key, "expected true or false");
    return obj[key].get<bool>();
  }

  // Members of `obj` not in `known` are errors (typos must not pass silently).
  Status OnlyKnown(const json& obj, const std::string& path,
                   std::initializer_list<std::string_view> known) const {
    if (!obj.is_object()) return Fail(path, "expected an object");
    for (const auto& [key, value] : obj.items()) {
      bool found = false;
      for (std::string_view k : known) found = found || k == key;
      if (!found) return Fail(path.empty() ? key : path + "." + key, "unknown member");
    }
    return {};
  }

  std::string OptionalString(const json& obj, const char* key) const {
    if (obj.is_object() && obj.contains(key) && obj[key].is_string()) {
      return obj[key].get<std::string>();
    }
    return {};
  }

  Result<std::vector<double>> Numbers(const json& obj, const std::string& path,
                                      const char* key) const {
    auto m = Member(obj, path, key);
    if (!m) return std::unexpected(m.error());
    if (!(*m)->is_array()) return Fail(path + "." + key, "expected an array of numbers");
    std::vector<double> out;
    out.reserve((*m)->size());
    for (std::size_t i = 0; i < (*m)->size(); ++i) {
      const json& v = (**m)[i];
      if (!v.is_number()) {
        return Fail(path + "." + key + "[" + std::to_string(i) + "]", "expected a number");
      }
      out.push_back(v.get<double>());
    }
    return out;
  }

  // Optional members read into `slot`, which keeps its value (the default) when absent.
  Status Read(const json& obj, const std::string& path, const char* key, double& slot) const {
    auto v = OptionalNumber(obj, path, key, slot);
    if (!v) return std::unexpected(v.error());
    slot = *v;
    return {};
  }
  Status Read(const json& obj, const std::string& path, const char* key, int& slot) const {
    auto v = OptionalInteger(obj, path, key, slot);
    if (!v) return std::unexpected(v.error());
    slot = *v;
    return {};
  }
  Status Read(const json& obj, const std::string& path, const char* key, bool& slot) const {
    auto v = OptionalBoolean(obj, path, key, slot);
    if (!v) return std::unexpected(v.error());
    slot = *v;
    return {};
  }

  // Parses a probecal document: valid JSON (errors give the byte offset), an object whose
  // "schema" is `schema` (else "not a probecal <what>") and whose "schema_version" is `version`.
  Result<json> ParseDocument(std::string_view bytes, std::string_view schema, int version,
                             std::string_view what) const {
    json doc;
    if (bytes.size() > kMaxJsonDocumentBytes) {
      return std::unexpected(Error{ErrorCode::kInvalidArgument,
                                   std::to_string(bytes.size() >> 20) + " MiB: larger than the " +
                                       std::to_string(kMaxJsonDocumentBytes >> 20) +
                                       " MiB a probecal document may be",
                                   source_, 0, -1});
    }
    try {
      doc = json::parse(bytes);
    } catch (const json::parse_error& e) {
      return std::unexpected(Error{ErrorCode::kParse, std::string("invalid JSON: ") + e.what(),
                                   source_, 0, static_cast<std::int64_t>(e.byte)});
    } catch (const json::exception& e) {  // e.g. out_of_range 406: a number beyond a double
      return std::unexpected(
          Error{ErrorCode::kParse, std::string("invalid JSON: ") + e.what(), source_, 0, -1});
    } catch (const std::bad_alloc&) {
      return std::unexpected(
          Error{ErrorCode::kInvalidArgument, "out of memory parsing the JSON", source_, 0, -1});
    }
    if (!doc.is_object() || OptionalString(doc, "schema") != schema) {
      return Fail("schema", "not a probecal " + std::string(what) +
                                " (schema != " + std::string(schema) + ")");
    }
    auto v = Integer(doc, "", "schema_version");
    if (!v) return std::unexpected(v.error());
    if (*v != version) {
      return Fail("schema_version", "version " + std::to_string(*v) +
                                        " is not supported (this build reads version " +
                                        std::to_string(version) + ")");
    }
    return doc;
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

// NaN and infinities become null (JSON has no spelling for them).
inline json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace probecal::json_support
