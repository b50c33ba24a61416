// The error type for bad user input (include/phong/error.h).
#include "phong/error.h"

namespace phong {

const char* errorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::FileNotFound: return "file-not-found";
    case ErrorCode::FileUnreadable: return "file-unreadable";
    case ErrorCode::JsonSyntax: return "json-syntax";
    case ErrorCode::JsonType: return "json-type";
    case ErrorCode::UnknownKey: return "unknown-key";
    case ErrorCode::InvalidValue: return "invalid-value";
    case ErrorCode::UnknownMaterial: return "unknown-material";
    case ErrorCode::MeshLoad: return "mesh-load";
    case ErrorCode::Output: return "output";
    case ErrorCode::Usage: return "usage";
  }
  return "unknown";
}

std::string formatError(const std::string& file, const std::string& where, const std::string& message) {
  // "scene.json:3:14: ..." for a line and column (the compilers' form), "scene.json: camera.fovy: ..." for
  // a JSON path.
  const bool lineColumn = !where.empty() && where[0] >= '0' && where[0] <= '9';
  std::string s;
  if (!file.empty()) s += file + (lineColumn && !where.empty() ? ":" : ": ");
  if (!where.empty()) s += where + ": ";
  s += message;
  // One line, always: a message that quotes user input must not break the line.
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

Error::Error(ErrorCode code, std::string file, std::string where, std::string message)
    : std::runtime_error(formatError(file, where, message)),
      code_(code),
      file_(std::move(file)),
      where_(std::move(where)),
      message_(std::move(message)) {}

}  // namespace phong
