#include "touchtrack/output/json_lines.h"

#include <cstdio>
#include <string>
#include <system_error>
#include <utility>

#include "touchtrack/core/error.h"

namespace touchtrack {

JsonLinesFile::JsonLinesFile(std::filesystem::path file, IfUnwritten if_unwritten)
    : file_(std::move(file)), if_unwritten_(if_unwritten), to_stdout_(file_.empty() || file_ == "-") {
  if (to_stdout_) return;
  out_.open(file_, std::ios::binary | std::ios::trunc);
  if (!out_) throw FileError(file_, "cannot be written");
}

JsonLinesFile::~JsonLinesFile() {
  if (to_stdout_ || wrote_ || if_unwritten_ == IfUnwritten::kKeep) return;
  out_.close();
  std::error_code error;
  std::filesystem::remove(file_, error);
}

void JsonLinesFile::Write(std::string_view line) {
  if (to_stdout_) {
    std::fwrite(line.data(), 1, line.size(), stdout);
    std::fputc('\n', stdout);
    std::fflush(stdout);
    return;
  }
  out_ << line << '\n';
  out_.flush();
  if (!out_) throw FileError(file_, "could not be written (disk full?)");
  wrote_ = true;
}

}  // namespace touchtrack
