#pragma once
// For the fuzz targets whose loaders take a path, as the CLI's do: a directory of this process's
// own laid out as deploy/ is (scenarios/, robots/, campaigns/), every shipped file linked into
// it, so that an input's relative references (`extends: paper-sim-base.yaml`, `file:
// ../robots/panda.urdf`, `scenario: ../scenarios/...`) resolve to shipped files; each input is
// written to one file there, overwritten by the next. And `require`, what a target aborts on.

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace tasksync::fuzz {

class InputFile {
 public:
  /// `folder`: where under the layout the input lives ("scenarios"); `name`: its file name.
  InputFile(const std::string& folder, const std::string& name) {
    namespace fs = std::filesystem;
    std::string pattern = (fs::temp_directory_path() / "tasksync-fuzz-XXXXXX").string();
    if (!mkdtemp(pattern.data())) {
      std::perror("fuzz: mkdtemp");
      std::abort();
    }
    root_ = pattern;
    const fs::path deploy = fs::path(TASKSYNC_SOURCE_DIR) / "deploy";
    for (const char* shipped : {"scenarios", "robots", "campaigns"}) {
      fs::create_directories(root_ / shipped);
      for (const fs::directory_entry& entry : fs::directory_iterator(deploy / shipped)) {
        fs::create_symlink(entry.path(), root_ / shipped / entry.path().filename());
      }
    }
    path_ = (root_ / folder / name).string();
  }
  ~InputFile() { std::filesystem::remove_all(root_); }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  /// Writes the input; returns its path.
  const std::string& write(std::string_view text) {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out) {
      std::perror("fuzz: writing the input file");
      std::abort();
    }
    return path_;
  }
  const std::filesystem::path& root() const { return root_; }

 private:
  std::filesystem::path root_;
  std::string path_;
};

/// Aborts, a finding, when a promise to the input's readers does not hold.
inline void require(bool holds, const char* what) {
  if (holds) return;
  std::fprintf(stderr, "fuzz: violated: %s\n", what);
  std::abort();
}

/// The path of a shipped file: "scenarios/paper-sim-base.yaml".
inline std::string shipped(const std::string& relative) {
  return (std::filesystem::path(TASKSYNC_SOURCE_DIR) / "deploy" / relative).string();
}

}  // namespace tasksync::fuzz
