// Files written so that a reader never sees half of one.
#pragma once

#include <filesystem>
#include <string_view>

namespace touchtrack {

// Writes `bytes` to `file` atomically: `<file>.tmp` in the same folder, written, optionally
// fsync'ed, then renamed over `file`. Images use kNone (a recorder writes two per frame;
// rename alone keeps readers from seeing half a file); JSON and ground-truth files kToDisk.
// Throws FileError when the file cannot be written (the message says why).
enum class FileSync { kNone, kToDisk };
void WriteFileAtomically(const std::filesystem::path& file, std::string_view bytes, FileSync sync);

}  // namespace touchtrack
