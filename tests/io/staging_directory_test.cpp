#include "resotherm/io/staging_directory.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <cerrno>
#include <filesystem>
#include <fstream>

#include "resotherm/io/data_error.hpp"
#include "support/cli.hpp"

namespace resotherm::io {
namespace {

namespace fs = std::filesystem;

void touch(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(StagingDirectory, FilesAppearOnCommitOnlyAndNeverOverAnInput) {
  const fs::path out = test::scratch_dir() / "out";
  fs::create_directories(out);
  touch(out / "run.dat", "the user's log");
  {
    StagingDirectory s(out, "index.html");
    touch(s.dir() / "index.html", "page");
    touch(s.dir() / "run.dat", "a figure's data");
    EXPECT_FALSE(fs::exists(out / "index.html"));
    EXPECT_THROW(s.commit({(out / "run.dat").string()}), DataError);
  }
  EXPECT_EQ(text_of(out / "run.dat"), "the user's log");
  EXPECT_FALSE(fs::exists(out / "index.html")) << "nothing moved";
  StagingDirectory s(out, "index.html");
  touch(s.dir() / "index.html", "page");
  s.commit({(out / "other.csv").string()});
  EXPECT_EQ(text_of(out / "index.html"), "page");
}

TEST(StagingDirectory, AKilledRunsFolderIsRemovedByTheNext) {
  const fs::path out = test::scratch_dir() / "out";
  // The folder of a process that is no more (and of one that is: kept).
  pid_t gone = 4194000;
  while (::kill(gone, 0) == 0 || errno != ESRCH) --gone;
  fs::create_directories(out / (".staging-" + std::to_string(gone)));
  fs::create_directories(out / ".staging-1");  // init: alive
  { StagingDirectory s(out, "index.html"); }
  EXPECT_FALSE(fs::exists(out / (".staging-" + std::to_string(gone))));
  EXPECT_TRUE(fs::exists(out / ".staging-1"));
}

}  // namespace
}  // namespace resotherm::io
