// Output protection in-process: atomic writes, stale temporaries, early output-path checks and
// the directory lock (the process-level behaviour is tests/cli/hardening_cli_test.cc).
#include "tests/scratch_dir.h"
#include "studies/io/atomic_file.h"

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "studies/io/directory_lock.h"
#include "studies/io/exit_codes.h"
#include "tests/read_text.h"

namespace roverhm {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A pid beyond Linux's pid_max (2^22): never a live process.
const std::string kDeadPid = "999999999";

class OutputProtection : public ScratchDirTest {
 protected:
  fs::path ScratchPath(const ::testing::TestInfo& info) const override {
    return fs::path(ROVERHM_BINARY_DIR) / "studies_io_test_files" / info.name();
  }
};

TEST_F(OutputProtection, TemporaryNamesAreRecognised) {
  EXPECT_TRUE(IsAtomicTemporaryName("summary.json.tmp.1234"));
  EXPECT_TRUE(IsAtomicTemporaryName("summary.json.tmp.1234.7"));
  EXPECT_FALSE(IsAtomicTemporaryName("summary.json"));
  EXPECT_FALSE(IsAtomicTemporaryName("notes.tmp.txt"));
  EXPECT_FALSE(IsAtomicTemporaryName("a.tmp."));
  EXPECT_FALSE(IsAtomicTemporaryName("a.tmp.12x"));
  EXPECT_FALSE(IsAtomicTemporaryName(".tmp.12"));
}

TEST_F(OutputProtection, AtomicWriteReplacesAndLeavesNoTemporary) {
  const std::string p = Path("out.txt");
  WriteFileAtomically(p, "one");
  WriteFileAtomically(p, "two");
  EXPECT_EQ(ReadText(p), "two");
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_FALSE(IsAtomicTemporaryName(e.path().filename().string())) << e.path();
  EXPECT_THROW(WriteFileAtomically(Path("missing/out.txt"), "x"), std::runtime_error);
}

TEST_F(OutputProtection, StaleTemporariesAreRemovedAndLiveOnesKept) {
  const std::string stale = Path("a.csv.tmp." + kDeadPid + ".0");
  const std::string old_style = Path("b.csv.tmp." + kDeadPid);
  const std::string live = Path("c.csv.tmp." + std::to_string(::getpid()) + ".0");  // ours: in flight
  for (const std::string& p : {stale, old_style, live}) std::ofstream(p) << "partial";
  EXPECT_FALSE(DirectoryHoldsOutputs(dir_.string())) << "temporaries are not outputs";
  EXPECT_EQ(RemoveStaleTemporaries(dir_.string()), 2);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_FALSE(fs::exists(old_style));
  EXPECT_TRUE(fs::exists(live));
  std::ofstream(Path("result.csv")) << "x";
  EXPECT_TRUE(DirectoryHoldsOutputs(dir_.string()));
  EXPECT_EQ(RemoveStaleTemporaries(Path("no_such_dir")), 0);
}

TEST_F(OutputProtection, OutputFileChecksNameTheFlag) {
  EXPECT_NO_THROW(CheckOutputFile("--out", Path("new.yaml"), false));
  EXPECT_NO_THROW(CheckOutputFile("--out", Path("not/yet/created.yaml"), false));
  std::ofstream(Path("exists.yaml")) << "x";
  EXPECT_THROW(CheckOutputFile("--out", Path("exists.yaml"), false), OutputRefusedError);
  EXPECT_NO_THROW(CheckOutputFile("--out", Path("exists.yaml"), true));
  try {
    CheckOutputFile("--out", dir_.string(), true);
    ADD_FAILURE() << "a directory accepted as --out file";
  } catch (const std::invalid_argument& e) {  // a bad argument: exit code 1
    EXPECT_THAT(e.what(), HasSubstr("--out"));
    EXPECT_THAT(e.what(), HasSubstr("is a directory"));
  }
  EXPECT_THROW(CheckOutputFile("--out", Path("exists.yaml") + "/x.yaml", false), std::invalid_argument);
  EXPECT_THROW(CheckOutputFile("--out", "/proc/roverhm.yaml", false), std::invalid_argument);
  EXPECT_NO_THROW(CheckOutputDirectory("--report", Path("report/sub")));
  EXPECT_THROW(CheckOutputDirectory("--report", Path("exists.yaml")), std::invalid_argument);
  EXPECT_THROW(CheckOutputDirectory("--report", "/proc/roverhm_report"), std::invalid_argument);
}

TEST_F(OutputProtection, DirectoryLockIsExclusiveAndReleased) {
  const std::string d = Path("locked");
  {
    const DirectoryLock first("--out", d);  // creates the directory
    EXPECT_TRUE(fs::exists(first.path()));
    EXPECT_FALSE(DirectoryHoldsOutputs(d)) << "the lock file is not an output";
    try {
      const DirectoryLock second("--out", d);  // another open file description: refused
      ADD_FAILURE() << "second lock acquired";
    } catch (const OutputRefusedError& e) {
      EXPECT_THAT(e.what(), HasSubstr("--out " + d + " is being written by another roverhm process (pid " +
                                      std::to_string(::getpid()) + ")"));
    }
  }
  EXPECT_FALSE(fs::exists(d + "/" + DirectoryLock::kFileName));
  EXPECT_NO_THROW(DirectoryLock("--out", d));
  std::ofstream(Path("file")) << "x";
  EXPECT_THROW(DirectoryLock("--out", Path("file")), std::invalid_argument);  // a bad --out: exit 1
}

TEST_F(OutputProtection, OnlyRegularFilesAreReplaced) {
  // A FIFO (and a device such as /dev/null) is refused by the early check, with or without
  // --force, and by the write itself; a regular file and a symbolic link are replaced.
  const std::string fifo = Path("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW(CheckOutputFile("--out", fifo, true), OutputRefusedError);
  EXPECT_THROW(CheckOutputFile("--out", "/dev/null", true), OutputRefusedError);
  try {
    WriteFileAtomically(fifo, "x");
    ADD_FAILURE() << "a FIFO was replaced";
  } catch (const OutputRefusedError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is a FIFO, not a regular file"));
  }
  EXPECT_EQ(ExitCodeOf(OutputRefusedError("")), kExitRefused);
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  std::ofstream(Path("target")) << "old";
  fs::create_symlink(Path("target"), Path("link"));
  EXPECT_NO_THROW(CheckOutputFile("--out", Path("link"), true));
  WriteFileAtomically(Path("link"), "new");
  EXPECT_EQ(ReadText(Path("link")), "new");
  EXPECT_EQ(ReadText(Path("target")), "old");  // the link is replaced, never its target
}

TEST_F(OutputProtection, AShortWriteFailsAndLeavesTheOldFile) {
  // A file-size limit makes write(2) fail (EFBIG) as a full disk does (ENOSPC): the write
  // throws a runtime_error (exit code 2), the target keeps its old content, no temporary stays.
  std::ofstream(Path("f.txt")) << "old";
  struct rlimit old {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  void (*previous)(int) = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = old;
  small.rlim_cur = 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  bool threw = false;
  try {
    WriteFileAtomically(Path("f.txt"), std::string(4096, 'x'));
  } catch (const std::runtime_error& e) {
    threw = true;
    EXPECT_EQ(ExitCodeOf(e), kExitWorkFailed);
    EXPECT_THAT(e.what(), HasSubstr("cannot write"));
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, previous);
  EXPECT_TRUE(threw);
  EXPECT_EQ(ReadText(Path("f.txt")), "old");
  for (const auto& e : fs::directory_iterator(dir_)) EXPECT_FALSE(IsAtomicTemporaryName(e.path().filename().string()));
}

}  // namespace
}  // namespace roverhm
