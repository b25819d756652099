#include "resotherm/io/staging_directory.hpp"

#include <unistd.h>

#include <vector>

#include "resotherm/io/data_error.hpp"
#include "resotherm/io/output_file.hpp"

namespace resotherm::io {

namespace fs = std::filesystem;

void check_output_folder(const fs::path& out_dir) {
  if (fs::exists(out_dir) && !fs::is_directory(out_dir))
    throw DataError(out_dir.string() + ": cannot write there: not a folder");
}

StagingDirectory::StagingDirectory(fs::path out_dir, std::string last_file)
    : out_dir_(std::move(out_dir)), last_file_(std::move(last_file)) {
  check_output_folder(out_dir_);
  created_out_ = !fs::exists(out_dir_);
  fs::create_directories(out_dir_);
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
