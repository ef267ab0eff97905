// KeptJson: one JSON value that gltf_json_scan.h kept from a glTF document.
//
// Why not nlohmann::json: its destructor allocates (it flattens children onto a
// heap stack), so running out of memory while an asset is opened could end the
// process inside it. A KeptJson is at most four levels deep (the keep rules
// allow no more), so it is destroyed by plain recursion, with no allocation.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace pwmesh::detail {

struct KeptJson {
  enum class Type : uint8_t { Null, Boolean, Unsigned, Negative, Float, String, Array, Object };

  Type type = Type::Null;
  bool boolean = false;
  uint64_t unsignedValue = 0;  // Unsigned: a non-negative integer
  int64_t negativeValue = 0;   // Negative: a negative integer
  double floatValue = 0;       // Float: a number written with a fraction or exponent
  std::string string;          // String
  std::vector<KeptJson> elements;  // Array; Object: the member values
  std::vector<std::string> keys;   // Object: the member names, unique, parallel to elements

  bool isObject() const { return type == Type::Object; }
  bool isArray() const { return type == Type::Array; }
  bool isString() const { return type == Type::String; }
  bool isUnsigned() const { return type == Type::Unsigned; }
  bool isNumber() const { return type == Type::Unsigned || type == Type::Negative || type == Type::Float; }
  // A number as a double (0 if not a number).
  double number() const {
    return type == Type::Unsigned ? double(unsignedValue) : type == Type::Negative ? double(negativeValue) : type == Type::Float ? floatValue : 0;
  }
  // Members of an object, elements of an array, 0 otherwise.
  size_t size() const { return isObject() || isArray() ? elements.size() : 0; }
  // An object's member, or nullptr.
  const KeptJson* find(std::string_view key) const {
    for (size_t i = 0; i < keys.size(); ++i)
      if (keys[i] == key) return &elements[i];
    return nullptr;
  }
  // An object's member slot, added if new (a repeated key replaces the value, as JSON parsers do).
  KeptJson& member(std::string key) {
    for (size_t i = 0; i < keys.size(); ++i)
      if (keys[i] == key) return elements[i] = KeptJson();
    keys.push_back(std::move(key));
    return elements.emplace_back();
  }
};

}  // namespace pwmesh::detail
