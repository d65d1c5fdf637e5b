#include "koopctl/io/output.hpp"

#include <fstream>

#include <unistd.h>

#include "koopctl/core/error.hpp"

namespace koopctl::io {

void OutputSet::Add(std::filesystem::path path, std::string content) {
  files_.emplace_back(std::move(path), std::move(content));
}

void OutputSet::AddJson(std::filesystem::path path, const Json& json) {
  Add(std::move(path), DumpJson(json));
}

void OutputSet::Commit() {
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> staged;
  const auto cleanup = [&staged] {
    for (const auto& [tmp, final_path] : staged) std::filesystem::remove(tmp);
  };
  for (const auto& [path, content] : files_) {
    std::error_code ec;
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) {
      cleanup();
      throw RunError(path.parent_path().string() + ": cannot create the folder: " + ec.message());
    }
    std::filesystem::path tmp = path;
    tmp += ".tmp." + std::to_string(::getpid());
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << content;
    out.flush();
    if (!out.good()) {
      std::filesystem::remove(tmp);
      cleanup();
      throw RunError(path.string() + ": cannot write the file");
    }
    staged.emplace_back(tmp, path);
  }
  for (const auto& [tmp, final_path] : staged) {
    std::error_code ec;
    std::filesystem::rename(tmp, final_path, ec);
    if (ec) {
      cleanup();
      throw RunError(final_path.string() + ": cannot move the file into place: " + ec.message());
    }
  }
  files_.clear();
}

std::string DumpJson(const Json& json) { return json.dump(2) + "\n"; }

}  // namespace koopctl::io
