#pragma once
// An FMU's zip archive (libzip): its entries, one entry's bytes, and unpacking into a
// fresh directory that is removed again with the object.
#include <string>
#include <vector>

struct zip;  // libzip's archive

namespace cosim {

class FmuArchive {
 public:
  /// Opens the archive (FmuError: missing, unreadable or not a zip).
  explicit FmuArchive(const std::string& path);
  ~FmuArchive();
  FmuArchive(const FmuArchive&) = delete;
  FmuArchive& operator=(const FmuArchive&) = delete;

  /// Every entry's name, as stored ("binaries/linux64/x.so", directories with a final /).
  const std::vector<std::string>& entries() const { return entries_; }
  /// One entry's content (FmuError naming the entry if the archive lacks it).
  std::string read(const std::string& entry) const;
  /// Writes every entry under `dir` (an existing directory); refuses names that would
  /// leave it (absolute, or with a `..` part).
  void extract_to(const std::string& dir) const;

 private:
  ::zip* zip_ = nullptr;
  std::vector<std::string> entries_;
};

/// A directory made fresh (mkdtemp) under the system's temporary directory, removed with
/// everything in it when the object goes.
class TemporaryDirectory {
 public:
  explicit TemporaryDirectory(const std::string& prefix);
  ~TemporaryDirectory();
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace cosim
