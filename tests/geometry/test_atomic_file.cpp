// Temporary files and the outputs renamed from them (geometry/atomic_file.h): where and how a
// temporary is made, that a failure or an unfinished transaction leaves nothing, and that a
// transaction renames all of its outputs or none.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <set>

#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using lw::testing::read_file;
using lw::testing::scratch_dir;
using lw::testing::write_file;

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> found;
  for (const auto& entry : fs::directory_iterator(dir)) found.push_back(entry.path().filename());
  return found;
}

TEST(AtomicFile, TemporaryIsAFreshHiddenRegularFileBesideTheTargetWithItsExtension) {
  const fs::path dir = scratch_dir();
  std::set<std::string> names;
  for (int i = 0; i < 20; ++i) {
    write_atomically(dir / "drawing.tif", [&](const fs::path& tmp) {
      EXPECT_EQ(tmp.parent_path(), dir);
      EXPECT_EQ(tmp.extension(), ".tif");
      EXPECT_EQ(tmp.filename().string().rfind(".drawing.tmp-", 0), 0u) << tmp;
      struct stat st {};
      ASSERT_EQ(::lstat(tmp.c_str(), &st), 0);
      EXPECT_TRUE(S_ISREG(st.st_mode));  // made by us, empty, not a link
      EXPECT_EQ(st.st_size, 0);
      names.insert(tmp.filename().string());
      write_file(tmp, "x");
    });
  }
  EXPECT_EQ(names.size(), 20u) << "names must be drawn at random, not counted";
  EXPECT_EQ(files_in(dir), std::vector<fs::path>{"drawing.tif"});
}

TEST(AtomicFile, ALinkAtTheTargetIsReplacedNotFollowed) {
  const fs::path dir = scratch_dir();
  write_file(dir / "victim.txt", "precious");
  fs::create_symlink(dir / "victim.txt", dir / "out.svg");
  write_text_atomically(dir / "out.svg", "<svg/>");
  EXPECT_EQ(read_file(dir / "victim.txt"), "precious");
  EXPECT_FALSE(fs::is_symlink(dir / "out.svg"));
  EXPECT_EQ(read_file(dir / "out.svg"), "<svg/>");
}

TEST(AtomicFile, AFailedWriterLeavesNothingAndItsMessageNamesTheTarget) {
  const fs::path dir = scratch_dir();
  try {
    write_atomically(dir / "out.png", [](const fs::path& tmp) { throw InputError(tmp.string() + ": disk full"); });
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "out.png").string() + ": disk full");
  }
  EXPECT_TRUE(files_in(dir).empty());
}

TEST(AtomicFile, UnwritableTargetsAreRefusedByName) {
  const fs::path dir = scratch_dir();
  fs::create_directory(dir / "folder.png");
  ::mkfifo((dir / "pipe.png").c_str(), 0600);
  const std::vector<std::pair<fs::path, std::string>> cases = {
      {dir / "folder.png", "it is a folder"},
      {dir / "missing" / "out.png", "does not exist"},
      {dir / "pipe.png", "not a regular file"},
      {dir / (std::string(300, 'n') + ".png"), "longer than its folder's limit"},
  };
  for (const auto& [target, needle] : cases) {
    try {
      check_output_writable(target);
      ADD_FAILURE() << target << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(target.string(), 0), 0u) << e.what();
    }
  }
  struct stat st {};
  ASSERT_EQ(::lstat((dir / "pipe.png").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

TEST(AtomicFile, ALongNameGetsAShortenedTemporary) {
  const fs::path dir = scratch_dir();
  const fs::path target = dir / (std::string(250, 'n') + ".png");  // 254 bytes: fits, its temporary would not
  write_atomically(target, [&](const fs::path& tmp) {
    EXPECT_LE(tmp.filename().string().size(), 255u);
    EXPECT_EQ(tmp.extension(), ".png");
    write_file(tmp, "png");
  });
  EXPECT_EQ(read_file(target), "png");
}

TEST(AtomicFile, ATransactionRenamesAllOrNone) {
  const fs::path dir = scratch_dir();
  write_file(dir / "a.svg", "old a");
  write_file(dir / "b.svg", "old b");
  try {
    OutputTransaction outputs;
    write_text_atomically(dir / "a.svg", "new a");
    EXPECT_EQ(read_file(dir / "a.svg"), "old a");  // complete, but not yet in place
    write_atomically(dir / "b.svg", [](const fs::path&) { throw InputError("late failure"); });
    outputs.commit();
  } catch (const InputError&) {
  }
  EXPECT_EQ(read_file(dir / "a.svg"), "old a");
  EXPECT_EQ(read_file(dir / "b.svg"), "old b");
  EXPECT_EQ(files_in(dir).size(), 2u);  // no temporaries

  {
    OutputTransaction outputs;
    write_text_atomically(dir / "a.svg", "new a");
    write_text_atomically(dir / "b.svg", "new b");
    outputs.commit();
  }
  EXPECT_EQ(read_file(dir / "a.svg"), "new a");
  EXPECT_EQ(read_file(dir / "b.svg"), "new b");
  EXPECT_EQ(files_in(dir).size(), 2u);
}

}  // namespace
}  // namespace lw
