// A JSON lines file written line by line, each line flushed as it is written, so that a
// stopped run keeps every complete line: track's --out and the event log (docs/formats.md).
#pragma once

#include <filesystem>
#include <fstream>
#include <string_view>

namespace touchtrack {

class JsonLinesFile {
 public:
  // What becomes of the file when it is closed before its first line.
  enum class IfUnwritten { kKeep, kRemove };

  // Creates (truncates) `file` up front, so that an unwritable path fails before any work;
  // "-" or an empty path is standard output. With IfUnwritten::kRemove the file is removed
  // again if closed before its first line: a run stopped by a bad argument found late leaves
  // no empty file behind to block the next one. Throws FileError when it cannot be written.
  explicit JsonLinesFile(std::filesystem::path file, IfUnwritten if_unwritten = IfUnwritten::kKeep);
  ~JsonLinesFile();
  JsonLinesFile(const JsonLinesFile&) = delete;
  JsonLinesFile& operator=(const JsonLinesFile&) = delete;

  // One line, without its newline (added here). Throws FileError when it could not be written.
  void Write(std::string_view line);

 private:
  std::filesystem::path file_;
  IfUnwritten if_unwritten_;
  std::ofstream out_;
  bool to_stdout_ = false;
  bool wrote_ = false;
};

}  // namespace touchtrack
