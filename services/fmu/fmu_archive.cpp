#include "fmu/fmu_archive.hpp"

#include <zip.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "fmu/fmu_description.hpp"

namespace cosim {

namespace fs = std::filesystem;

FmuArchive::FmuArchive(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw FmuError("no such file");
  int error = 0;
  zip_ = zip_open(path.c_str(), ZIP_RDONLY, &error);
  if (zip_ == nullptr) {
    zip_error_t e;
    zip_error_init_with_code(&e, error);
    const std::string why = zip_error_strerror(&e);
    zip_error_fini(&e);
    throw FmuError(error == ZIP_ER_NOZIP ? "not a zip archive (an FMU is one)"
                                         : "cannot open the archive: " + why);
  }
  const zip_int64_t n = zip_get_num_entries(zip_, 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    const char* name = zip_get_name(zip_, static_cast<zip_uint64_t>(i), 0);
    if (name != nullptr) entries_.emplace_back(name);
  }
}

FmuArchive::~FmuArchive() {
  if (zip_ != nullptr) zip_discard(zip_);
}

std::string FmuArchive::read(const std::string& entry) const {
  zip_stat_t st;
  zip_stat_init(&st);
  if (zip_stat(zip_, entry.c_str(), 0, &st) != 0) throw FmuError("the archive has no " + entry);
  zip_file_t* file = zip_fopen(zip_, entry.c_str(), 0);
  if (file == nullptr) throw FmuError("cannot read " + entry + ": " + zip_strerror(zip_));
  std::string out(static_cast<std::size_t>(st.size), '\0');
  const zip_int64_t got = zip_fread(file, out.data(), out.size());
  zip_fclose(file);
  if (got < 0 || static_cast<std::size_t>(got) != out.size())
    throw FmuError("cannot read " + entry + ": the archive is damaged");
  return out;
}

void FmuArchive::extract_to(const std::string& dir) const {
  for (const std::string& name : entries_) {
    const fs::path relative(name);
    bool escapes = relative.is_absolute();
    for (const fs::path& part : relative) escapes = escapes || part == "..";
    if (escapes)
      throw FmuError("the archive's entry " + name + " would be written outside the FMU");
    const fs::path target = fs::path(dir) / relative;
    if (!name.empty() && name.back() == '/') {
      fs::create_directories(target);
      continue;
    }
    fs::create_directories(target.parent_path());
    const std::string bytes = read(name);
    std::ofstream out(target, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) throw FmuError("cannot unpack " + name + " into " + dir);
  }
}

TemporaryDirectory::TemporaryDirectory(const std::string& prefix) {
  std::string pattern = (fs::temp_directory_path() / (prefix + "-XXXXXX")).string();
  if (mkdtemp(pattern.data()) == nullptr)
    throw FmuError("cannot make a directory like " + pattern + " to unpack the FMU into");
  path_ = pattern;
}

TemporaryDirectory::~TemporaryDirectory() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

}  // namespace cosim
