#include "resotherm/io/output_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "support/cli.hpp"

namespace {

using resotherm::io::OutputFile;
using resotherm::test::read_file;
using resotherm::test::scratch_dir;
using resotherm::test::write_file;

TEST(OutputFile, WithoutCommitTheExistingFileStaysAsItWas) {
  auto dir = scratch_dir();
  write_file(dir / "out.csv", "precious\n");
  {
    OutputFile out((dir / "out.csv").string());
    out.write("half a result");
  }
  EXPECT_EQ(read_file(dir / "out.csv"), "precious\n");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);  // no temporary left
}

// Names of 234 to 255 bytes are valid; the temporary name added 22 bytes.
TEST(OutputFile, NamesUpToTheLongestAFileSystemTakesAreWritten) {
  auto dir = scratch_dir();
  for (const std::size_t length : {233, 234, 250, 255}) {
    const auto path = dir / std::string(length, 'n');
    write_file(path, "old\n");  // replaced, not only created
    OutputFile out(path.string());
    out.write("new\n");
    out.commit();
    EXPECT_EQ(read_file(path), "new\n") << length;
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 4);  // no temporary left
}

TEST(OutputFile, CommitReplacesTheFile) {
  auto dir = scratch_dir();
  write_file(dir / "out.csv", "old\n");
  OutputFile out((dir / "out.csv").string());
  out.write("new\n");
  out.commit();
  EXPECT_EQ(read_file(dir / "out.csv"), "new\n");
}

}  // namespace

// Outputs on hostile paths.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <thread>

#include "resotherm/io/data_error.hpp"

namespace {

using resotherm::io::DataError;

std::size_t entries(const std::filesystem::path& dir) {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir), {}));
}

TEST(OutputFileHostile, RefusesAnOutputThatIsAnInput) {
  auto dir = scratch_dir();
  write_file(dir / "log.csv", "precious\n");
  std::filesystem::create_symlink("log.csv", dir / "alias.csv");
  EXPECT_THROW(resotherm::io::check_output_not_input((dir / "log.csv").string(), {(dir / "log.csv").string()}),
               DataError);
  EXPECT_THROW(resotherm::io::check_output_not_input((dir / "alias.csv").string(), {(dir / "log.csv").string()}),
               DataError);
  EXPECT_NO_THROW(resotherm::io::check_output_not_input((dir / "new.csv").string(), {(dir / "log.csv").string()}));
  EXPECT_NO_THROW(resotherm::io::check_output_not_input("-", {"-"}));
}

TEST(OutputFileHostile, WritesIntoAFifoInsteadOfReplacingIt) {
  auto dir = scratch_dir();
  const auto fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] { got = read_file(fifo); });
  {
    OutputFile out(fifo.string());
    out.write("through the pipe\n");
    out.commit();
  }
  reader.join();
  EXPECT_EQ(got, "through the pipe\n");
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode)) << "the FIFO was replaced by a regular file";
  EXPECT_EQ(entries(dir), 1u);
}

TEST(OutputFileHostile, AFullDeviceBehindASymlinkIsAnError) {
  auto dir = scratch_dir();
  std::filesystem::create_symlink("/dev/full", dir / "out.csv");
  EXPECT_THROW(
      {
        OutputFile out((dir / "out.csv").string());
        out.write("lost\n");
        out.commit();
      },
      DataError);
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "out.csv"));
  EXPECT_EQ(entries(dir), 1u);
}

TEST(OutputFileHostile, DevNullIsWrittenInPlace) {
  OutputFile out("/dev/null");
  EXPECT_TRUE(out.direct());
  out.write("discarded\n");
  out.commit();
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

TEST(OutputFileHostile, APlantedSymlinkAtTheOldTemporaryNameIsNotFollowed) {
  auto dir = scratch_dir();
  write_file(dir / "victim", "victim\n");
  // The old, predictable name: <out>.tmp-<pid>.
  std::filesystem::create_symlink(dir / "victim", (dir / "out.csv").string() + ".tmp-" + std::to_string(::getpid()));
  resotherm::io::write_text_file((dir / "out.csv").string(), "result\n");
  EXPECT_EQ(read_file(dir / "victim"), "victim\n");
  EXPECT_EQ(read_file(dir / "out.csv"), "result\n");
}

TEST(OutputFileHostile, TheTemporaryHasAnUnpredictableName) {
  auto dir = scratch_dir();
  OutputFile a((dir / "out.csv").string());
  OutputFile b((dir / "out.csv").string());  // two in one process: two names
  EXPECT_EQ(entries(dir), 2u);
}

TEST(OutputFileHostile, KeepsTheModeOfAnExistingOutput) {
  auto dir = scratch_dir();
  write_file(dir / "out.csv", "old\n");
  ASSERT_EQ(::chmod((dir / "out.csv").c_str(), 0640), 0);
  resotherm::io::write_text_file((dir / "out.csv").string(), "new\n");
  struct stat st {};
  ASSERT_EQ(::stat((dir / "out.csv").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);
}

TEST(OutputFileHostile, ASymlinkedOutputStaysALink) {
  auto dir = scratch_dir();
  write_file(dir / "real.csv", "old\n");
  std::filesystem::create_symlink("real.csv", dir / "link.csv");
  resotherm::io::write_text_file((dir / "link.csv").string(), "new\n");
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "link.csv"));
  EXPECT_EQ(read_file(dir / "real.csv"), "new\n");
}

TEST(OutputFileHostile, RefusesToSplitAHardLink) {
  auto dir = scratch_dir();
  write_file(dir / "out.csv", "old\n");
  std::filesystem::create_hard_link(dir / "out.csv", dir / "other.csv");
  try {
    OutputFile out((dir / "out.csv").string());
    ADD_FAILURE() << "no error";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("hard links"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_file(dir / "other.csv"), "old\n");
  EXPECT_EQ(entries(dir), 2u);
}

TEST(OutputFileHostile, ASignalRemovesTheTemporary) {
  auto dir = scratch_dir();
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      OutputFile out((dir / "out.csv").string());
      out.write(std::string(3 << 20, 'x'));  // flushed into the temporary
      ::raise(sig);
      ::_exit(0);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "status " << status;
    EXPECT_EQ(entries(dir), 0u) << "temporary left behind after signal " << sig;
  }
}

}  // namespace
