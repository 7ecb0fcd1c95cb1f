// The file system as an adversary: links planted where temporaries might go, signals while
// outputs are being written, a disk that fills up, a read-only folder, a sparse input, reads
// and writes outside a confinement, and outputs that must not depend on the time of the run.
// Tests that need their own small file system mount a tmpfs in a private mount namespace
// (root only); elsewhere they are skipped, saying why.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <thread>

#include "test_bad_input_run.h"
#include "test_support.h"
#include "../geometry/test_robust_inputs.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using lw::testing::leftover_temporaries;
using lw::testing::read_file;
using lw::testing::run_linework_limited;
using lw::testing::RunResult;
using lw::testing::scratch_dir;
using lw::testing::write_file;

std::vector<std::string> render(const fs::path& mesh, std::vector<std::string> outputs, std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"render", mesh.string()};
  for (const std::string& o : outputs) args.insert(args.end(), {"-o", o});
  if (std::find(extra.begin(), extra.end(), "--size") == extra.end()) args.insert(args.end(), {"--size", "160x120"});
  args.insert(args.end(), {"--samples", "1", "--quiet"});
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

fs::path box_in(const fs::path& dir) {
  write_file(dir / "box.obj", robust::obj_text(robust::unit_box()));
  return dir / "box.obj";
}

// A tmpfs of `bytes` at `dir`, visible to this process and its children only. Empty when it
// could be mounted, else why not (not root, no mount namespaces).
std::string mount_tmpfs(const fs::path& dir, std::size_t bytes, bool read_only = false) {
  static const std::string namespace_problem = [] {
    if (::unshare(CLONE_NEWNS) != 0) return std::string("unshare(CLONE_NEWNS): ") + std::strerror(errno);
    if (::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0)
      return std::string("mount --make-rprivate /: ") + std::strerror(errno);
    return std::string();
  }();
  if (!namespace_problem.empty()) return namespace_problem;
  fs::create_directories(dir);
  const std::string options = "size=" + std::to_string(bytes);
  if (::mount("tmpfs", dir.c_str(), "tmpfs", read_only ? MS_RDONLY : 0, options.c_str()) != 0)
    return std::string("mount tmpfs: ") + std::strerror(errno);
  return {};
}

struct Unmount {
  fs::path dir;
  ~Unmount() { ::umount2(dir.c_str(), MNT_DETACH); }
};

// ---- planted links ----

TEST(HostileFiles, LinksPlantedAtGuessableTemporaryNamesAreNeverFollowed) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = box_in(dir);
  write_file(dir / "victim.txt", "precious");
  // The old scheme was ".STEM.tmpPID-N.EXT": cover the next few hundred PIDs, and the output
  // names themselves.
  int last_pid = 0;
  std::ifstream("/proc/sys/kernel/ns_last_pid") >> last_pid;
  const std::vector<std::string> exts = {".png", ".svg", ".pdf", ".tif"};
  for (const std::string& ext : exts) {
    for (int pid = last_pid + 1; pid <= last_pid + 300; ++pid)
      for (int n = 0; n < 3; ++n)
        fs::create_symlink(dir / "victim.txt", dir / (".drawing.tmp" + std::to_string(pid) + "-" + std::to_string(n) + ext));
    fs::create_symlink(dir / "victim.txt", dir / ("drawing" + ext));
  }
  std::vector<std::string> outputs;
  for (const std::string& ext : exts) outputs.push_back((dir / ("drawing" + ext)).string());
  const RunResult run = run_linework_limited(render(mesh, outputs));
  ASSERT_EQ(run.exit_code, 0) << run.describe();
  EXPECT_EQ(read_file(dir / "victim.txt"), "precious");
  for (const std::string& ext : exts) {
    EXPECT_FALSE(fs::is_symlink(dir / ("drawing" + ext))) << ext;
    EXPECT_GT(fs::file_size(dir / ("drawing" + ext)), 100u) << ext;
  }
  for (const auto& entry : fs::directory_iterator(dir)) {  // what is left are the planted links
    if (entry.path().filename().string()[0] == '.') {
      EXPECT_TRUE(fs::is_symlink(entry.symlink_status())) << entry.path();
    }
  }
}

// ---- signals ----

class SignalWhileWriting : public ::testing::TestWithParam<int> {};

TEST_P(SignalWhileWriting, RemovesEveryTemporaryAndEndsByTheSignal) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = box_in(dir);
  // Large 16-bit outputs: writing takes long enough to be caught with a temporary alive.
  const std::vector<std::string> args =
      render(mesh, {(dir / "big.png").string(), (dir / "big.tif").string()},
             {"--size", "5000x5000", "--bits", "16", "--style", "none"});
  std::vector<std::string> argv_text{lw::testing::linework_binary().string()};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ASSERT_GT(pid, 0);
  bool seen = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!seen && std::chrono::steady_clock::now() < deadline) {
    if (::waitpid(pid, nullptr, WNOHANG) == pid) break;  // ended before a temporary was seen
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().filename().string().find(".tmp-") != std::string::npos) seen = true;
    if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (seen) ::kill(pid, GetParam());
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(seen) << "no temporary was ever seen; the run ended with status " << status;
  ASSERT_TRUE(WIFSIGNALED(status)) << "status " << status;
  EXPECT_EQ(WTERMSIG(status), GetParam());
  EXPECT_TRUE(leftover_temporaries(dir).empty()) << leftover_temporaries(dir).front();
  EXPECT_FALSE(fs::exists(dir / "big.png"));
  EXPECT_FALSE(fs::exists(dir / "big.tif"));
}

INSTANTIATE_TEST_SUITE_P(Signals, SignalWhileWriting, ::testing::Values(SIGINT, SIGTERM, SIGHUP),
                         [](const ::testing::TestParamInfo<int>& p) { return std::string(sigabbrev_np(p.param)); });

// ---- a full disk, a read-only folder ----

TEST(HostileFiles, ADiskFullOnTheLastOutputLeavesTheOldSetAndNamesTheOutput) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = box_in(dir);
  const fs::path disk = dir / "disk";
  if (const std::string why = mount_tmpfs(disk, 256 * 1024); !why.empty()) GTEST_SKIP() << why;
  const Unmount unmount{disk};
  // Sizes first, written elsewhere: the disk is then made to hold a.png but not b.tif too.
  const std::vector<std::string> extra = {"--size", "800x600", "--transparent", "--bits", "16"};
  ASSERT_EQ(run_linework_limited(render(mesh, {(dir / "a.png").string(), (dir / "b.tif").string()}, extra)).exit_code, 0);
  const std::uintmax_t a_bytes = fs::file_size(dir / "a.png"), b_bytes = fs::file_size(dir / "b.tif");
  ASSERT_GT(b_bytes, 32u * 1024u) << "b.tif must be large for this test";
  const std::size_t capacity = std::size_t((a_bytes + 4095) / 4096 * 4096 + 3 * 4096);  // a.png and the two old files
  ASSERT_LT(capacity + 16 * 1024, a_bytes + b_bytes);
  ::umount2(disk.c_str(), MNT_DETACH);
  ASSERT_EQ(mount_tmpfs(disk, capacity), "");
  write_file(disk / "a.png", "old a");
  write_file(disk / "b.tif", "old b");
  const RunResult run = run_linework_limited(render(mesh, {(disk / "a.png").string(), (disk / "b.tif").string()}, extra));
  ASSERT_FALSE(run.crashed()) << run.describe();
  EXPECT_EQ(run.exit_code, 2) << run.describe();
  EXPECT_NE(run.output.find((disk / "b.tif").string()), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find(".tmp"), std::string::npos) << "names a temporary: " << run.output;
  EXPECT_TRUE(read_file(disk / "a.png") == "old a") << "a.png was replaced";
  EXPECT_TRUE(read_file(disk / "b.tif") == "old b") << "b.tif was replaced";
  EXPECT_TRUE(leftover_temporaries(disk).empty()) << leftover_temporaries(disk).front();
}

TEST(HostileFiles, ADiskFullUnderJpegIsAnErrorNamingTheFile) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = box_in(dir);
  const fs::path disk = dir / "disk";
  if (const std::string why = mount_tmpfs(disk, 4096); !why.empty()) GTEST_SKIP() << why;
  const Unmount unmount{disk};
  const RunResult run =
      run_linework_limited(render(mesh, {(disk / "c.jpg").string()}, {"--size", "1200x900", "--style", "gooch"}));
  ASSERT_FALSE(run.crashed()) << run.describe();
  EXPECT_EQ(run.exit_code, 2) << run.describe();  // libjpeg's own exit(1) would say nothing
  EXPECT_NE(run.output.find((disk / "c.jpg").string()), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("space left"), std::string::npos) << run.output;
  EXPECT_TRUE(leftover_temporaries(disk).empty()) << leftover_temporaries(disk).front();
}

TEST(HostileFiles, AReadOnlyFolderIsRefusedBeforeRendering) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = box_in(dir);
  const fs::path disk = dir / "ro";
  if (const std::string why = mount_tmpfs(disk, 65536, true); !why.empty()) GTEST_SKIP() << why;
  const Unmount unmount{disk};
  // A render that would take minutes: refused before any of it.
  const RunResult run = run_linework_limited(render(mesh, {(disk / "out.png").string()}, {"--size", "12000x12000"}));
  ASSERT_FALSE(run.crashed()) << run.describe();
  ASSERT_FALSE(run.timed_out) << run.describe();
  EXPECT_EQ(run.exit_code, 2) << run.describe();
  EXPECT_NE(run.output.find("read-only"), std::string::npos) << run.output;
}

TEST(HostileFiles, OutputsThatAreFoldersOrPipesAreRefusedBeforeRendering) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = box_in(dir);
  fs::create_directory(dir / "folder.png");
  ::mkfifo((dir / "pipe.png").c_str(), 0600);
  for (const char* name : {"folder.png", "pipe.png"}) {
    const RunResult run =
        run_linework_limited(render(mesh, {(dir / "fine.png").string(), (dir / name).string()}, {"--size", "12000x12000"}));
    ASSERT_FALSE(run.timed_out) << run.describe();
    EXPECT_EQ(run.exit_code, 2) << run.describe();
    EXPECT_NE(run.output.find(name), std::string::npos) << run.output;
    EXPECT_FALSE(fs::exists(dir / "fine.png"));
  }
  struct stat st {};
  ASSERT_EQ(::lstat((dir / "pipe.png").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode)) << "the pipe was replaced";
}

// ---- a sparse input ----

TEST(HostileFiles, ASparseFileIsReadLazilyNotPulledIntoMemory) {
  const fs::path dir = scratch_dir();
  // A binary PLY of the 12-triangle box, then 20 GB of holes.
  const fs::path ply = dir / "sparse.ply";
  write_file(ply, robust::ply_binary(robust::unit_box()));
  constexpr std::uintmax_t kSize = std::uintmax_t(20) << 30;
  fs::resize_file(ply, kSize);
  const RunResult run = run_linework_limited(render(ply, {(dir / "out.png").string()}));
  ASSERT_FALSE(run.crashed()) << run.describe();
  ASSERT_FALSE(run.timed_out) << run.describe();
  EXPECT_TRUE(run.exit_code == 0 || run.exit_code == 2) << run.describe();
  // How much of the file sits in the page cache now: what the run pulled in.
  const int fd = ::open(ply.c_str(), O_RDONLY);
  ASSERT_GE(fd, 0);
  void* map = ::mmap(nullptr, kSize, PROT_READ, MAP_SHARED, fd, 0);
  ASSERT_NE(map, MAP_FAILED);
  const std::size_t page = std::size_t(::sysconf(_SC_PAGESIZE));
  std::vector<unsigned char> resident((kSize + page - 1) / page);
  ASSERT_EQ(::mincore(map, kSize, resident.data()), 0);
  std::size_t pages = 0;
  for (unsigned char r : resident) pages += r & 1;
  ::munmap(map, kSize);
  ::close(fd);
  fs::remove(ply);
  EXPECT_LT(pages * page, std::size_t(256) << 20) << "the run pulled " << (pages * page >> 20) << " MB into memory";
}

// ---- confinement ----

TEST(HostileFiles, AConfinedRunRefusesReadsAndWritesOutsideItsFolders) {
  const fs::path dir = scratch_dir();
  box_in(dir / "outside");
  box_in(dir / "scene");
  write_file(dir / "outside" / "secret.bin", std::string(36, '\1'));
  fs::create_directories(dir / "out");
  const auto run_scene = [&](const std::string& json, std::vector<std::string> extra) {
    write_file(dir / "scene" / "scene.json", json);
    std::vector<std::string> args{"render", "--scene", (dir / "scene" / "scene.json").string(), "--size", "100x80",
                                  "--samples", "1", "--quiet", "--confine", (dir / "scene").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_linework_limited(args);
  };
  // The mesh beside the scene, output into --output-dir: fine.
  RunResult run = run_scene(R"({"meshes": ["box.obj"], "outputs": ["a.png"]})", {"--output-dir", (dir / "out").string()});
  EXPECT_EQ(run.exit_code, 0) << run.describe();
  EXPECT_TRUE(fs::exists(dir / "out" / "a.png"));
  // A mesh through "..", an output through "..", an absolute output: refused.
  run = run_scene(R"({"meshes": ["../outside/box.obj"], "outputs": ["b.png"]})", {});
  EXPECT_EQ(run.exit_code, 2) << run.describe();
  EXPECT_NE(run.output.find("outside the confined folders"), std::string::npos) << run.output;
  for (const std::string& output : {std::string("../outside/c.png"), (dir / "outside" / "d.png").string()}) {
    run = run_scene(R"({"meshes": ["box.obj"], "outputs": [")" + output + R"("]})", {});
    EXPECT_EQ(run.exit_code, 2) << run.describe();
    EXPECT_NE(run.output.find("outside the confined folders"), std::string::npos) << run.output;
  }
  EXPECT_FALSE(fs::exists(dir / "outside" / "c.png"));
  EXPECT_FALSE(fs::exists(dir / "outside" / "d.png"));
  // A glTF buffer naming a file outside (it would be read as vertex data): refused.
  std::string gltf =
      R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":36,"uri":"../outside/secret.bin"}],)"
      R"("bufferViews":[{"buffer":0,"byteLength":36}],"accessors":[{"bufferView":0,"componentType":5126,"count":3,)"
      R"("type":"VEC3","min":[0,0,0],"max":[1,1,1]}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
      R"("nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],"scene":0})";
  write_file(dir / "scene" / "steal.gltf", gltf);
  run = run_scene(R"({"meshes": ["steal.gltf"], "outputs": ["e.png"]})", {});
  EXPECT_EQ(run.exit_code, 2) << run.describe();
  EXPECT_NE(run.output.find("secret.bin"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(dir / "scene" / "e.png"));
}

// ---- determinism ----

class SameBytesEveryRun : public ::testing::TestWithParam<std::string> {};

TEST_P(SameBytesEveryRun, WithoutSourceDateEpochAndWithIt) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = box_in(dir);
  const std::string ext = GetParam();
  ::unsetenv("SOURCE_DATE_EPOCH");
  // The same command twice (vector files carry the command line in their metadata).
  ASSERT_EQ(run_linework_limited(render(mesh, {(dir / ("a" + ext)).string()})).exit_code, 0);
  fs::rename(dir / ("a" + ext), dir / ("first" + ext));
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // a clock in seconds has moved on
  ASSERT_EQ(run_linework_limited(render(mesh, {(dir / ("a" + ext)).string()})).exit_code, 0);
  EXPECT_TRUE(read_file(dir / ("first" + ext)) == read_file(dir / ("a" + ext))) << ext << " differs between runs";

  ::setenv("SOURCE_DATE_EPOCH", "1000000000", 1);  // 2001-09-09 01:46:40 UTC
  const RunResult dated = run_linework_limited(render(mesh, {(dir / ("c" + ext)).string()}));
  ::unsetenv("SOURCE_DATE_EPOCH");
  ASSERT_EQ(dated.exit_code, 0) << dated.describe();
  const std::string bytes = read_file(dir / ("c" + ext));
  const bool has_date = bytes.find("20010909014640") != std::string::npos || bytes.find("2001:09:09 01:46:40") != std::string::npos;
  if (ext == ".pdf" || ext == ".tif") {
    EXPECT_TRUE(has_date) << ext << " does not carry SOURCE_DATE_EPOCH";
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, SameBytesEveryRun, ::testing::Values(".pdf", ".tif", ".exr", ".png", ".svg"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param.substr(1); });

}  // namespace
}  // namespace lw
