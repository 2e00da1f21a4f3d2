// Faults the tools must survive with a clear message, a non-zero exit and no truncated or half-written
// output: an output folder that cannot be written, a full disk, a missing dataset, SIGINT during a render.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "test_support.h"

namespace nk {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int status;
  std::string output;
};

Outcome run_tool(const std::string& command) {
  const std::string log = fs::temp_directory_path() / ("nk_fault_" + std::to_string(::getpid()) + ".log");
  const int s = std::system((command + " > " + log + " 2>&1").c_str());
  return {WIFEXITED(s) ? WEXITSTATUS(s) : -1, test::read_file(log)};
}

std::string nkc(const std::string& args) {
  return std::string(NKC_EXE) + " compile --catalog " + NKC_SOURCE_DIR + "/nk_data/catalog.json --cie " + NKC_SOURCE_DIR + "/cie/catalog.json " + args;
}

// Every regular file under dir with its content.
std::map<std::string, std::string> snapshot(const std::string& dir) {
  std::map<std::string, std::string> m;
  for (const auto& f : fs::directory_iterator(dir)) m[f.path().filename().string()] = test::read_file(f.path().string());
  return m;
}

TEST(Faults, OutputFolderThatCannotBeCreated) {
  const Outcome a = run_tool(nkc("--out /etc/passwd/luts"));  // a path under a file: not even root can create it
  EXPECT_EQ(a.status, 1);
  EXPECT_NE(a.output.find("/etc/passwd/luts: cannot create the output folder"), std::string::npos) << a.output;
  const Outcome b = run_tool(std::string(NKRENDER_EXE) + " --width 8 --height 8 --spp 1 -q -o /etc/passwd/x/render");
  EXPECT_EQ(b.status, 1);
  EXPECT_NE(b.output.find("/etc/passwd/x"), std::string::npos) << b.output;
}

TEST(Faults, MissingDatasetFailsNamingItAndWritesNothing) {
  REQUIRE_DATA();
  const std::string dir = test::scratch_dir("missing");
  ASSERT_EQ(run_tool(nkc("--out " + dir + "/out")).status, 0);
  const auto before = snapshot(dir + "/out");
  test::write_file(dir, "catalog.json", R"({"materials": [{"name": "gold", "dataset": "nk/freesnell/au.nk"},
    {"name": "unobtainium", "dataset": "nk/freesnell/deleted.nk"}]})");
  const Outcome r = run_tool(std::string(NKC_EXE) + " compile --catalog " + dir + "/catalog.json --out " + dir + "/out");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("unobtainium: nk/freesnell/deleted.nk: not found in the data search path"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("nothing was written"), std::string::npos) << r.output;
  EXPECT_EQ(snapshot(dir + "/out"), before);
}

// A full disk: a 256 KiB tmpfs. Needs permission to mount; skipped (saying so) where there is none.
class FullDisk : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::scratch_dir("fulldisk");
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, "size=256k") != 0) GTEST_SKIP() << "cannot mount a small tmpfs here (not root?)";
    mounted_ = true;
  }
  void TearDown() override {
    if (mounted_) ::umount(dir_.c_str());
  }
  std::string dir_;
  bool mounted_ = false;
};

TEST_F(FullDisk, CompileLeavesThePreviousOutputsIntact) {
  REQUIRE_DATA();
  ASSERT_EQ(run_tool(nkc("--angles 8 --out " + dir_)).status, 0);  // a small set that fits
  const auto before = snapshot(dir_);
  const Outcome r = run_tool(nkc("--out " + dir_));  // the full set does not
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
  EXPECT_EQ(snapshot(dir_), before);  // byte for byte, and no temporaries left behind
}

TEST_F(FullDisk, RenderLeavesThePreviousImageIntact) {
  ASSERT_EQ(run_tool(std::string(NKRENDER_EXE) + " --width 16 --height 16 --spp 1 -q -o " + dir_ + "/render").status, 0);
  const auto before = snapshot(dir_);
  const Outcome r = run_tool(std::string(NKRENDER_EXE) + " --width 200 --height 200 --spp 1 -q -o " + dir_ + "/render");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
  EXPECT_EQ(snapshot(dir_), before);
}

TEST(Faults, SigintWritesThePartialImageUnderItsOwnName) {
  const std::string dir = test::scratch_dir("sigint"), base = dir + "/render";
  ASSERT_EQ(run_tool(std::string(NKRENDER_EXE) + " --width 16 --height 16 --spp 1 -q -o " + base).status, 0);
  const std::string complete = test::read_file(base + ".png");
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen("/dev/null", "w", stderr) || !freopen("/dev/null", "w", stdout)) _exit(126);
    execl(NKRENDER_EXE, NKRENDER_EXE, "--width", "512", "--height", "512", "--spp", "4000", "--threads", "1", "-o", base.c_str(), nullptr);
    _exit(127);
  }
  ::usleep(800 * 1000);
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_TRUE(fs::exists(base + ".partial.exr"));
  EXPECT_TRUE(fs::exists(base + ".partial.png"));
  EXPECT_EQ(test::read_file(base + ".png"), complete);  // the previous complete image is untouched
  for (const auto& f : fs::directory_iterator(dir)) EXPECT_EQ(f.path().string().find(".tmp."), std::string::npos) << f.path();
}

}  // namespace
}  // namespace nk
