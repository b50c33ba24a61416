// Small helpers on scene-file JSON shared by the parser (scene_parser.cpp) and the key-path editor
// (scene_edit.cpp): the type names their messages use and the nesting-depth check done on the raw text.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace phong::io {

inline std::string typeName(const nlohmann::ordered_json& j) {
  switch (j.type()) {
    case nlohmann::ordered_json::value_t::null: return "null";
    case nlohmann::ordered_json::value_t::boolean: return "a boolean";
    case nlohmann::ordered_json::value_t::number_integer:
    case nlohmann::ordered_json::value_t::number_unsigned:
    case nlohmann::ordered_json::value_t::number_float: return "a number";
    case nlohmann::ordered_json::value_t::string: return "a string";
    case nlohmann::ordered_json::value_t::array: return "an array";
    case nlohmann::ordered_json::value_t::object: return "an object";
    default: return "a binary value";
  }
}

// The offset of the bracket that opens nesting level `maxDepth + 1`, to locate a NestingTooDeep.
inline std::size_t offsetBeyondDepth(const std::string& text, std::size_t maxDepth) {
  std::size_t depth = 0;
  bool inString = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '{' || c == '[') {
      if (++depth > maxDepth) return i;
    } else if (c == '}' || c == ']') {
      if (depth > 0) --depth;
    }
  }
  return text.size();
}

}  // namespace phong::io
