// Small helpers on scene-file JSON shared by the parser (scene_parser.cpp), the key-path editor
// (scene_edit.cpp) and `compare`'s value lists (tools/compare.cpp): the type names their messages use, the
// spelling of a value's JSON path, and a scanner of the raw text (strings and bracket depth).
#pragma once

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <string>
#include <string_view>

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

// A character of a key written bare in a path: letters, digits, `_` and `-`.
inline bool isIdentifierChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; }

// The spelling of a path in every message: "camera" + "fovy" → "camera.fovy", "objects" + 2 → "objects[2]",
// and a key not made of identifier characters bracketed: materials["a b"].
inline std::string childPath(const std::string& path, std::string_view key) {
  if (!key.empty() && std::all_of(key.begin(), key.end(), isIdentifierChar))
    return path.empty() ? std::string(key) : path + "." + std::string(key);
  std::string escaped;
  for (char c : key) {
    if (c == '"' || c == '\\') escaped += '\\';
    escaped += c;
  }
  return path + "[\"" + escaped + "\"]";
}
inline std::string indexPath(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

// Where JSON text is, character by character: inside a string or not, and how deeply brackets nest
// outside strings. feed() each character in order.
struct JsonScanner {
  std::size_t depth = 0;
  bool inString = false, escaped = false;

  // Returns +1 for a bracket that opens a level, -1 for one that closes it, else 0.
  int feed(char c) {
    if (inString) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        inString = false;
      return 0;
    }
    if (c == '"') {
      inString = true;
    } else if (c == '{' || c == '[') {
      ++depth;
      return 1;
    } else if ((c == '}' || c == ']') && depth > 0) {
      --depth;
      return -1;
    }
    return 0;
  }
};

// The offset of the bracket that opens nesting level `maxDepth + 1`, to locate a NestingTooDeep.
inline std::size_t offsetBeyondDepth(const std::string& text, std::size_t maxDepth) {
  JsonScanner scan;
  for (std::size_t i = 0; i < text.size(); ++i)
    if (scan.feed(text[i]) > 0 && scan.depth > maxDepth) return i;
  return text.size();
}

}  // namespace phong::io
