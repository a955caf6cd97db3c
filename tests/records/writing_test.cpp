// How output folders are written (records/writing.h): a file is whole under its final name or
// absent, a failed write names the system's reason, and the INCOMPLETE marker says which command
// did not finish.
#include "uavsim/records/writing.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>

#include "support/files.h"
#include "support/program.h"
#include "uavsim/records/run_folder.h"

namespace uavsim::records {
namespace {

namespace fs = std::filesystem;
using testing::Mentions;
using testing::ReadFile;
using testing::ScratchDir;

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const WriteError& e) {
    return e.what();
  }
  return "";
}

TEST(AtomicFile, AppearsUnderItsNameOnlyWhenCommitted) {
  ScratchDir dir("atomic_commit");
  {
    AtomicFile file(dir / "a.csv");
    std::fputs("x,y\n1,2\n", file.get());
    EXPECT_TRUE(fs::exists(dir / "a.csv.tmp"));
    EXPECT_FALSE(fs::exists(dir / "a.csv"));
    file.Commit();
  }
  EXPECT_EQ(ReadFile(dir / "a.csv"), "x,y\n1,2\n");
  EXPECT_FALSE(fs::exists(dir / "a.csv.tmp"));
  {
    AtomicFile abandoned(dir / "b.csv");
    std::fputs("half", abandoned.get());
  }
  EXPECT_FALSE(fs::exists(dir / "b.csv"));
  EXPECT_FALSE(fs::exists(dir / "b.csv.tmp"));
}

// /dev/full answers every write with ENOSPC, as a full disk does: the temporary name is a link to
// it. The reason survives the buffering (a plain FILE reports only "an error", errno long gone).
TEST(AtomicFile, AFullDiskIsAWriteErrorNamingTheReasonAndLeavesNoFile) {
  ScratchDir dir("atomic_full");
  for (const std::size_t buffer :
       {std::size_t{16}, std::size_t{1} << 20}) {  // fails in a write, or at the flush
    fs::create_symlink("/dev/full", dir / "a.csv.tmp");
    const std::string message = MessageOf([&] {
      AtomicFile file(dir / "a.csv", buffer);
      for (int k = 0; k < 100; ++k) std::fputs("0123456789,0123456789\n", file.get());
      EXPECT_EQ(file.error() != 0, buffer == 16);
      file.Commit();
    });
    EXPECT_EQ(message,
              "cannot write " + (dir / "a.csv.tmp").string() + ": No space left on device");
    EXPECT_FALSE(fs::exists(dir / "a.csv")) << "a truncated file under the final name";
    EXPECT_FALSE(fs::is_symlink(dir / "a.csv.tmp")) << "the temporary file was left";
  }
}

TEST(AtomicFile, AFolderThatIsNotThereIsAWriteErrorAtOnce) {
  ScratchDir dir("atomic_missing");
  EXPECT_EQ(
      MessageOf([&] { AtomicFile file(dir / "nowhere" / "a.csv"); }),
      "cannot write " + (dir / "nowhere" / "a.csv.tmp").string() + ": No such file or directory");
}

TEST(IncompleteMarker, NamesTheCommandUntilCleared) {
  ScratchDir dir("marker");
  EXPECT_EQ(IncompleteBy(dir.path()), std::nullopt);
  MarkIncomplete(dir / "run", "render");
  EXPECT_EQ(IncompleteBy(dir / "run"), "render");
  EXPECT_TRUE(Mentions(ReadFile(dir / "run" / kIncompleteMarker), "uavsim render did not finish"));
  MarkIncomplete(dir / "run", "train");
  EXPECT_EQ(IncompleteBy(dir / "run"), "train");
  ClearIncomplete(dir / "run");
  EXPECT_EQ(IncompleteBy(dir / "run"), std::nullopt);
  ClearIncomplete(dir / "run");  // nothing to clear: not an error
  WriteTextAtomically(dir / "run" / kIncompleteMarker, "written by hand\n");
  EXPECT_EQ(IncompleteBy(dir / "run"), "unknown");
}

TEST(IncompleteMarker, AMarkerThatCannotBeWrittenIsAWriteError) {
  ScratchDir dir("marker_blocked");
  WriteTextAtomically(dir / "file", "in the way\n");
  EXPECT_TRUE(Mentions(MessageOf([&] { MarkIncomplete(dir / "file" / "run", "run"); }),
                       "cannot create the folder " + (dir / "file" / "run").string()));
}

TEST(IncompleteMarker, AnIncompleteRunIsNotReadButOtherStagesAre) {
  ScratchDir dir("marker_run");
  EXPECT_NO_THROW(RefuseIncompleteRun(dir.path()));
  MarkIncomplete(dir.path(), "render");
  EXPECT_NO_THROW(RefuseIncompleteRun(dir.path()));  // the records are whole; the dataset is not
  for (const char* by : {"run", "unknown"}) {
    WriteTextAtomically(dir / kIncompleteMarker,
                        std::string(by) == "run" ? "uavsim run did not finish\n" : "?\n");
    try {
      RefuseIncompleteRun(dir.path());
      ADD_FAILURE() << by << ": read";
    } catch (const RunFolderError& e) {
      EXPECT_TRUE(Mentions(
          e.what(), dir.path().string() + " is incomplete: `uavsim " + by + "` stopped there"))
          << e.what();
      EXPECT_TRUE(
          Mentions(e.what(), "the same `uavsim run` command with --force flies the run again"))
          << e.what();
    }
  }
}

}  // namespace
}  // namespace uavsim::records
