#pragma once
// Shared by the configuration-loader fuzz targets: each input is written to a file in a
// private temporary folder and handed to the real loader by path, so the file reading and
// byte checks are fuzzed along with the YAML. A loader must load the file or throw
// ConfigError; any other exception escapes LLVMFuzzerTestOneInput and is reported as a
// crash. LLRR_SOURCE_DIR (a compile definition) locates the files a board refers to.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <utility>

namespace llrr::fuzz {

class ConfigScratch {
 public:
  // `copies`: {file under LLRR_SOURCE_DIR, name in the folder}, files the fuzzed input may
  // refer to by a relative name (robot: robot.yaml).
  explicit ConfigScratch(std::initializer_list<std::pair<const char*, const char*>> copies = {}) {
    std::string tmpl = (std::filesystem::temp_directory_path() / "llrr_fuzz_XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) std::abort();
    dir_ = tmpl;
    for (const auto& [source, name] : copies) {
      std::error_code ec;
      std::filesystem::copy_file(std::filesystem::path(LLRR_SOURCE_DIR) / source, dir_ / name,
                                 std::filesystem::copy_options::overwrite_existing, ec);
      if (ec) std::abort();
    }
  }
  ConfigScratch(const ConfigScratch&) = delete;
  ConfigScratch& operator=(const ConfigScratch&) = delete;
  ~ConfigScratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  std::string write(const char* name, const std::uint8_t* data, std::size_t size) const {
    const std::filesystem::path p = dir_ / name;
    std::FILE* f = std::fopen(p.c_str(), "wb");
    if (f == nullptr) std::abort();
    if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
    if (std::fclose(f) != 0) std::abort();
    return p.string();
  }

 private:
  std::filesystem::path dir_;
};

}  // namespace llrr::fuzz
