// phong/error.h — the one error type for bad user input.
//
// Every failure caused by what a user gave us (a scene file, a mesh file, a command-line value, an output
// path) is reported by throwing phong::Error. It carries a code, the file it concerns, an optional location
// (line/column for text formats, a JSON path for scene files) and a one-line message. Only apps/ decides to
// exit; the library never prints and never calls exit().
//
// Degenerate geometry is not an error: it is dropped and counted (see RenderStats, MeshFile::stats).
#pragma once

#include <stdexcept>
#include <string>

namespace phong {

enum class ErrorCode {
  FileNotFound,     // the file does not exist
  FileUnreadable,   // exists but cannot be read (permissions, a directory, I/O error)
  JsonSyntax,       // the scene file is not valid JSON
  JsonType,         // a value has the wrong JSON type (string where a number is expected, ...)
  UnknownKey,       // a key the format does not define (typos never fall back to defaults)
  InvalidValue,     // the right type but an illegal value (fovy outside (0,180), near >= far, ...)
  UnknownMaterial,  // an object names a material the scene does not define
  MeshLoad,         // a mesh file that cannot be read as a mesh
  Output,           // the output file cannot be written
  Usage,            // a command-line value is malformed (apps map this to exit code 2)
};

const char* errorCodeName(ErrorCode code);

class Error : public std::runtime_error {
 public:
  // file: the file the problem is in ("" when none); where: "12:5" or a JSON path like "lights[0].diffuse"
  // ("" when the whole file is concerned); message: what is wrong, without the file name.
  Error(ErrorCode code, std::string file, std::string where, std::string message);

  ErrorCode code() const { return code_; }
  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  ErrorCode code_;
  std::string file_, where_, message_;
};

// "file: where: message" ("file:12:5: message" for a line and column) on one line (parts that are empty are left out); this is what()'s text too.
std::string formatError(const std::string& file, const std::string& where, const std::string& message);

}  // namespace phong
