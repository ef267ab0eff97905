// Checked access to glTF JSON properties (internal to the converter library).
// nlohmann::json throws on a type mismatch; these return a Status instead, so
// a malformed file becomes a one-line error rather than an exception.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "pwmesh/status.h"

namespace pwmesh::gltf_json {

using Json = nlohmann::json;

inline bool has(const Json& object, const char* key) { return object.is_object() && object.contains(key); }

// The array document[key], or nullptr when it is absent or not an array.
inline const Json* findArray(const Json& object, const char* key) {
  if (!has(object, key)) return nullptr;
  const Json& value = object.at(key);
  return value.is_array() ? &value : nullptr;
}

inline size_t arraySize(const Json& object, const char* key) {
  const Json* array = findArray(object, key);
  return array ? array->size() : 0;
}

// A non-negative integer (an integral float such as 4.0 is accepted too).
inline bool asUint(const Json& value, uint64_t* out) {
  if (value.is_number_unsigned()) {
    *out = value.get<uint64_t>();
    return true;
  }
  if (value.is_number_integer()) {  // a signed integer (e.g. assigned from an int)
    const int64_t v = value.get<int64_t>();
    if (v < 0) return false;
    *out = static_cast<uint64_t>(v);
    return true;
  }
  if (value.is_number_float()) {
    const double d = value.get<double>();
    if (!(d >= 0.0) || d > 9007199254740992.0 || std::floor(d) != d) return false;
    *out = static_cast<uint64_t>(d);
    return true;
  }
  return false;
}

inline Status getUint(const Json& object, const char* key, uint64_t* out) {
  if (!has(object, key)) return errorStatus(StatusCode::ParseError, std::string("'") + key + "' is missing");
  if (!asUint(object.at(key), out))
    return errorStatus(StatusCode::ParseError, std::string("'") + key + "' must be a non-negative integer");
  return Status::ok();
}

inline Status getOptionalUint(const Json& object, const char* key, uint64_t defaultValue, uint64_t* out) {
  if (!has(object, key)) {
    *out = defaultValue;
    return Status::ok();
  }
  return getUint(object, key, out);
}

inline Status getString(const Json& object, const char* key, std::string* out) {
  if (!has(object, key)) return errorStatus(StatusCode::ParseError, std::string("'") + key + "' is missing");
  const Json& value = object.at(key);
  if (!value.is_string()) return errorStatus(StatusCode::ParseError, std::string("'") + key + "' must be a string");
  *out = value.get<std::string>();
  return Status::ok();
}

inline bool getBool(const Json& object, const char* key, bool defaultValue) {
  if (!has(object, key) || !object.at(key).is_boolean()) return defaultValue;
  return object.at(key).get<bool>();
}

// Calls f(mesh, primitive, json) on every primitive of the document (J is
// Json or const Json).
template <typename J, typename F>
void forEachPrimitive(J& document, F&& f) {
  if (!findArray(document, "meshes")) return;
  auto& meshes = document.at("meshes");
  for (size_t m = 0; m < meshes.size(); ++m) {
    if (!findArray(meshes[m], "primitives")) continue;
    auto& primitives = meshes[m].at("primitives");
    for (size_t p = 0; p < primitives.size(); ++p) f(int(m), int(p), primitives[p]);
  }
}

}  // namespace pwmesh::gltf_json
