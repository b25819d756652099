#include "resotherm/io/staging_directory.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <vector>

#include "resotherm/io/data_error.hpp"
#include "resotherm/io/output_file.hpp"

namespace resotherm::io {

namespace fs = std::filesystem;

void check_output_folder(const fs::path& out_dir) {
  if (fs::exists(out_dir) && !fs::is_directory(out_dir))
    throw DataError(fmt::format("{}: cannot write there: not a folder", out_dir.string()));
}

StagingDirectory::StagingDirectory(fs::path out_dir, std::string last_file)
    : out_dir_(std::move(out_dir)), last_file_(std::move(last_file)) {
  if (out_dir_.empty()) throw DataError("the output folder is an empty name");
  check_output_folder(out_dir_);
  created_out_ = !fs::exists(out_dir_);
  try {
    fs::create_directories(out_dir_);
  } catch (const fs::filesystem_error& e) {
    throw DataError(fmt::format("{}: cannot make the folder: {}", out_dir_.string(), e.code().message()));
  }
  // A run killed before its destructor left its staging folder: removed
  // once its process is gone.
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(out_dir_, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(".staging-", 0) != 0 || name.size() > 20) continue;
    const std::string pid = name.substr(9);
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    if (::kill(static_cast<pid_t>(std::stol(pid)), 0) != 0 && errno == ESRCH) fs::remove_all(entry.path(), ec);
  }
  dir_ = out_dir_ / (".staging-" + std::to_string(::getpid()));
  fs::remove_all(dir_);
  fs::create_directories(dir_);
}

StagingDirectory::~StagingDirectory() {
  std::error_code ec;
  fs::remove_all(dir_, ec);
  if (!committed_ && created_out_) fs::remove(out_dir_, ec);  // only if still empty
}

void StagingDirectory::commit(const std::vector<std::string>& inputs) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir_))
    if (entry.path().filename() != last_file_) files.push_back(entry.path().filename());
  if (fs::exists(dir_ / last_file_)) files.push_back(last_file_);  // last: the set appears whole or not at all
  for (const auto& f : files) check_output_not_input((out_dir_ / f).string(), inputs);
  for (const auto& f : files) fs::rename(dir_ / f, out_dir_ / f);
  committed_ = true;
}

}  // namespace resotherm::io
