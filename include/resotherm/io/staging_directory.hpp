#pragma once
// A folder of outputs that appears only on success, the OutputFile rule for
// several files: they are written into a staging folder inside the target
// folder and moved into it by commit(), `last_file` last, so that a reader
// never sees a half-written set. Destroyed without commit(), it removes the
// staging folder (and the target folder if it created it and it is empty).
#include <filesystem>
#include <string>
#include <vector>

namespace resotherm::io {

// A DataError ("DIR: cannot write there: not a folder") when out_dir exists
// and is not a folder: called before the work whose outputs go there.
void check_output_folder(const std::filesystem::path& out_dir);

class StagingDirectory {
 public:
  StagingDirectory(std::filesystem::path out_dir, std::string last_file);
  ~StagingDirectory();
  StagingDirectory(const StagingDirectory&) = delete;
  StagingDirectory& operator=(const StagingDirectory&) = delete;

  // Where to write the files.
  const std::filesystem::path& dir() const noexcept { return dir_; }
  // Moves the files in, unless one would replace one of `inputs` (a run
  // log named run_raw.dat in the report's folder): then a DataError and
  // nothing moved (check_output_not_input).
  void commit(const std::vector<std::string>& inputs = {});

 private:
  std::filesystem::path out_dir_;
  std::filesystem::path dir_;
  std::string last_file_;
  bool created_out_ = false;
  bool committed_ = false;
};

}  // namespace resotherm::io
