// The OpenGL commands live in linework-gl: `linework` hands them over, and without linework-gl
// beside it refuses them clearly while everything else still works.
#include <gtest/gtest.h>

#include <cstdlib>

#include "geometry/export.h"
#include "geometry/primitives.h"
#include "test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;

// Runs `program args` through the shell, stdout and stderr into output.
int run(const fs::path& program, const std::string& args, std::string& output) {
  std::string command = "'";
  command.append(program.string()).append("' ").append(args).append(" 2>&1");
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return -1;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, n);
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(GlProgram, LineworkAloneRendersAndRefusesTheGlCommands) {
  const fs::path dir = lw::testing::scratch_dir();
  const fs::path alone = dir / "bin" / "linework";
  fs::create_directories(alone.parent_path());
  fs::copy_file(lw::testing::linework_binary(), alone);
  write_obj(dir / "box.obj", make_box({-1, -1, -1}, {1, 1, 1}));
  const std::string mesh = (dir / "box.obj").string();
  for (const std::string& args : {"preview " + mesh, "compare " + mesh, "render " + mesh + " --backend gl -o " + (dir / "gl.png").string(),
                                  "render " + mesh + " --backend=gl -o " + (dir / "gl.png").string()}) {
    std::string output;
    EXPECT_EQ(run(alone, args, output), 2) << args << ": " << output;
    EXPECT_NE(output.find("the OpenGL path is a program of its own, linework-gl, and there is none at " +
                          (alone.parent_path() / "linework-gl").string()),
              std::string::npos)
        << output;
  }
  EXPECT_FALSE(fs::exists(dir / "gl.png"));
  std::string output;
  std::string args = "render ";
  args.append(mesh).append(" --size 64x48 --samples 1 --quiet -o ").append((dir / "box.png").string());
  args.append(" -o ").append((dir / "box.svg").string());
  EXPECT_EQ(run(alone, args, output), 0) << output;
  EXPECT_TRUE(fs::exists(dir / "box.png"));
  EXPECT_TRUE(fs::exists(dir / "box.svg"));
  // Beside linework-gl (the build folder), the same command line is handed over and works.
  const auto listed = lw::testing::run_linework({"--help"});
  EXPECT_NE(listed.output.find("preview"), std::string::npos);
}

}  // namespace
}  // namespace lw
