#include "icedem/io/output_folder.hpp"

#include <fmt/format.h>

#include "icedem/io/input_error.hpp"

namespace icedem {

namespace fs = std::filesystem;

void prepare_output_folder(const fs::path& out, bool force, const std::set<std::string>& names,
                           const std::string& what) {
  if (!fs::exists(out)) return;
  if (!force) {
    throw InputError(
        "", 0, "--out",
        fmt::format("output folder '{}' exists; use --force to replace it", out.string()));
  }
  if (!fs::is_directory(out)) {
    throw InputError("", 0, "--out", fmt::format("'{}' is not a folder", out.string()));
  }
  for (const auto& entry : fs::directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    if (names.count(name) == 0) {
      throw InputError("", 0, "--out",
                       fmt::format("'{}' holds '{}', which icedem did not write: --force replaces "
                                   "only {}; choose another folder",
                                   out.string(), name, what));
    }
  }
  for (const std::string& name : names) fs::remove_all(out / name);
}

}  // namespace icedem
