// What may be opened (regular files only) and where (a confinement), and reads of a mapped
// file that shrinks under the reader (geometry/file_policy.h, geometry/mapped_file.h).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "geometry/file_policy.h"
#include "geometry/import_detail.h"
#include "test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using lw::testing::scratch_dir;
using lw::testing::write_file;

TEST(FilePolicy, OnlyRegularFilesMayBeRead) {
  const fs::path dir = scratch_dir();
  write_file(dir / "mesh.obj", "v 0 0 0\n");
  ::mkfifo((dir / "fifo.png").c_str(), 0600);
  fs::create_symlink("/dev/zero", dir / "zero.png");
  fs::create_symlink(dir / "fifo.png", dir / "fifo_link.png");
  fs::create_directory(dir / "folder.png");
  EXPECT_EQ(input_file_problem(dir / "mesh.obj"), "");
  for (const char* name : {"fifo.png", "zero.png", "fifo_link.png"})
    EXPECT_EQ(input_file_problem(dir / name), "not a regular file (a device, FIFO or socket)") << name;
  EXPECT_EQ(input_file_problem("/dev/urandom"), "not a regular file (a device, FIFO or socket)");
  EXPECT_EQ(input_file_problem(dir / "folder.png"), "not a regular file (a folder)");
  EXPECT_EQ(input_file_problem(dir / "none.png"), "file not found");
}

TEST(FilePolicy, AConfinementRefusesWhatLiesOutsideAfterLinksAndDotDot) {
  const fs::path dir = scratch_dir();
  write_file(dir / "inside" / "a.obj", "v 0 0 0\n");
  write_file(dir / "outside" / "b.obj", "v 0 0 0\n");
  fs::create_symlink(dir / "outside" / "b.obj", dir / "inside" / "link.obj");
  confine_to({dir / "inside"});
  EXPECT_EQ(input_file_problem(dir / "inside" / "a.obj"), "");
  EXPECT_EQ(confinement_problem(dir / "inside" / "new.png"), "");  // an output not yet written
  EXPECT_NE(input_file_problem(dir / "outside" / "b.obj"), "");
  EXPECT_NE(input_file_problem(dir / "inside" / ".." / "outside" / "b.obj"), "");
  EXPECT_NE(input_file_problem(dir / "inside" / "link.obj"), "");
  EXPECT_NE(confinement_problem(dir / "outside" / "new.png"), "");
  EXPECT_NE(confinement_problem(dir / "insider.png"), "") << "a name sharing the folder's prefix is outside";
  confine_to({});
  EXPECT_EQ(input_file_problem(dir / "outside" / "b.obj"), "");
}

TEST(MappedFile, AFileTruncatedWhileMappedReadsAsZerosAndSaysSo) {
  const fs::path dir = scratch_dir();
  const long page = ::sysconf(_SC_PAGESIZE);
  write_file(dir / "mesh.ply", std::string(std::size_t(4 * page), 'x'));
  const import_detail::FileBytes bytes = import_detail::read_file_bytes(dir / "mesh.ply");
  ASSERT_EQ(bytes.size, std::size_t(4 * page));
  EXPECT_EQ(bytes.begin()[3 * page], 'x');
  EXPECT_FALSE(bytes.shrank());
  ASSERT_EQ(::truncate((dir / "mesh.ply").c_str(), page), 0);
  // Past the new end: without the guard, SIGBUS ends the test binary here.
  EXPECT_EQ(bytes.begin()[3 * page + 5], '\0');
  EXPECT_TRUE(bytes.shrank());
  EXPECT_EQ(bytes.begin()[10], 'x');  // what is still in the file is still read
}

}  // namespace
}  // namespace lw
