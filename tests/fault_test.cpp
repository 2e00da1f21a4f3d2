// Faults the tools must survive with a clear message, a non-zero exit and no truncated or half-written
// output: an output folder that cannot be written, a full disk, a missing dataset, SIGINT during a render.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include "test_support.h"

namespace nk {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int status;
  std::string output;
};

// Runs a command, its output captured in a scratch folder of its own (removed on return).
Outcome run_tool(const std::string& command) {
  const test::ScratchDir dir("fault_log");
  const std::string log = dir / "log.txt";
  const int s = std::system((command + " > " + log + " 2>&1").c_str());
  return {WIFEXITED(s) ? WEXITSTATUS(s) : -1, test::read_file(log)};
}

// nkc compile of gold alone: the faults below do not need the whole catalog, which only takes longer.
std::string nkc_gold(const test::ScratchDir& dir, const std::string& args) {
  const std::string catalog =
      test::write_file(dir, "gold.json", R"({"materials": [{"name": "gold", "dataset": "nk/freesnell/au.nk"}]})");
  return std::string(NKC_EXE) + " compile --catalog " + catalog + " --cie " + NKC_SOURCE_DIR + "/cie/catalog.json " +
         args;
}

// Every regular file under dir with its content.
std::map<std::string, std::string> snapshot(const std::string& dir) {
  std::map<std::string, std::string> m;
  for (const auto& f : fs::directory_iterator(dir))
    m[f.path().filename().string()] = test::read_file(f.path().string());
  return m;
}

TEST(Faults, OutputFolderThatCannotBeCreated) {
  const test::ScratchDir dir("uncreatable");
  const Outcome a =
      run_tool(nkc_gold(dir, "--out /etc/passwd/luts"));  // a path under a file: not even root can create it
  EXPECT_EQ(a.status, 1);
  EXPECT_NE(a.output.find("/etc/passwd/luts: cannot create the output folder"), std::string::npos) << a.output;
  const Outcome b = run_tool(std::string(NKRENDER_EXE) + " --width 8 --height 8 --spp 1 -q -o /etc/passwd/x/render");
  EXPECT_EQ(b.status, 1);
  EXPECT_NE(b.output.find("/etc/passwd/x"), std::string::npos) << b.output;
}

TEST(Faults, MissingDatasetFailsNamingItAndWritesNothing) {
  REQUIRE_DATA();
  const test::ScratchDir dir("missing");
  ASSERT_EQ(run_tool(nkc_gold(dir, "--out " + dir / "out")).status, 0);
  const auto before = snapshot(dir / "out");
  test::write_file(dir, "catalog.json", R"({"materials": [{"name": "gold", "dataset": "nk/freesnell/au.nk"},
    {"name": "unobtainium", "dataset": "nk/freesnell/deleted.nk"}]})");
  const Outcome r =
      run_tool(std::string(NKC_EXE) + " compile --catalog " + dir / "catalog.json" + " --out " + dir / "out");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("unobtainium: nk/freesnell/deleted.nk: not found in the data search path"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("nothing was written"), std::string::npos) << r.output;
  EXPECT_EQ(snapshot(dir / "out"), before);
}

// A full disk: a small tmpfs over the scratch folder. Needs permission to mount; skipped (saying so) where
// there is none.
class FullDisk : public testing::Test {
 protected:
  bool mount_tmpfs(size_t kib) {
    mounted_ = ::mount("tmpfs", dir_.c_str(), "tmpfs", 0, ("size=" + std::to_string(kib) + "k").c_str()) == 0;
    return mounted_;
  }
  void TearDown() override {
    if (mounted_) ::umount(dir_.c_str());
  }
  test::ScratchDir scratch_{"fulldisk"};  // removed after TearDown has unmounted it
  const std::string dir_ = scratch_.path;
  bool mounted_ = false;
};

// The pages (4 KiB) the files under dir take on a tmpfs.
size_t kib_on_tmpfs(const std::string& dir) {
  size_t kib = 0;
  for (const auto& f : fs::directory_iterator(dir)) kib += 4 * ((f.file_size() + 4095) / 4096);
  return kib;
}

TEST_F(FullDisk, CompileLeavesThePreviousOutputsIntact) {
  REQUIRE_DATA();
  // One metal with 8 angles, first into a plain folder to measure it; the disk is made that size plus 64 KiB,
  // so the same metal with 1024 angles (larger tables, written beside the previous ones) cannot fit.
  const test::ScratchDir probe("fulldisk_probe");
  const std::string compile = nkc_gold(probe, "--out ");
  const Outcome measured = run_tool(compile + probe / "small" + " --angles 8");
  ASSERT_EQ(measured.status, 0) << measured.output;
  if (!mount_tmpfs(kib_on_tmpfs(probe / "small") + 64)) GTEST_SKIP() << "cannot mount a small tmpfs here (not root?)";
  const Outcome small = run_tool(compile + dir_ + " --angles 8");  // the small set fits
  ASSERT_EQ(small.status, 0) << small.output;
  const auto before = snapshot(dir_);
  const Outcome r = run_tool(compile + dir_);  // the full one does not
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
  EXPECT_EQ(snapshot(dir_), before);  // byte for byte, and no temporaries left behind
}

TEST_F(FullDisk, RenderLeavesThePreviousImageIntact) {
  if (!mount_tmpfs(256)) GTEST_SKIP() << "cannot mount a small tmpfs here (not root?)";
  ASSERT_EQ(run_tool(std::string(NKRENDER_EXE) + " --width 16 --height 16 --spp 1 -q -o " + dir_ + "/render").status,
            0);
  const auto before = snapshot(dir_);
  const Outcome r = run_tool(std::string(NKRENDER_EXE) + " --width 200 --height 200 --spp 1 -q -o " + dir_ + "/render");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
  EXPECT_EQ(snapshot(dir_), before);
}

// Reads what `fd` has until `done(text)` holds, the writer closes it, or `seconds` have passed.
std::string read_until(int fd, double seconds, const std::function<bool(const std::string&)>& done) {
  std::string text;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done(text)) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) break;
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left)) <= 0) continue;
    char buf[512];
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;  // closed: the child is gone
    text.append(buf, static_cast<size_t>(n));
  }
  return text;
}

TEST(Faults, SigintWritesThePartialImageUnderItsOwnName) {
  const test::ScratchDir dir("sigint");
  const std::string base = dir / "render";
  ASSERT_EQ(run_tool(std::string(NKRENDER_EXE) + " --width 16 --height 16 --spp 1 -q -o " + base).status, 0);
  const std::string complete = test::read_file(base + ".png");
  int err[2];
  ASSERT_EQ(::pipe(err), 0);
  const pid_t pid = fork();
  if (pid == 0) {
    ::close(err[0]);
    if (::dup2(err[1], STDERR_FILENO) < 0 || !freopen("/dev/null", "w", stdout)) _exit(126);
    execl(NKRENDER_EXE, NKRENDER_EXE, "--width", "512", "--height", "512", "--spp", "4000", "--threads", "1", "-o",
          base.c_str(), nullptr);
    _exit(127);
  }
  ::close(err[1]);
  // The render has begun once the progress bar has printed its first line (its 0% line when stderr is not
  // a terminal): then SIGINT, at most 20 s later.
  const std::string first = read_until(err[0], 20, [](const std::string& t) {
    return t.find("%") != std::string::npos && t.find('\n') != std::string::npos;
  });
  const bool started = first.find('%') != std::string::npos;
  ::kill(pid, started ? SIGINT : SIGKILL);
  // Drain stderr until the child closes it (so it never blocks on a full pipe), again bounded.
  const std::string rest = read_until(err[0], 20, [](const std::string&) { return false; });
  ::close(err[0]);
  int status = 0;
  bool reaped = false;
  for (int i = 0; i < 2000 && !reaped; ++i) {  // up to 20 s, then it is stopped
    reaped = ::waitpid(pid, &status, WNOHANG) == pid;
    if (!reaped) ::usleep(10 * 1000);
  }
  if (!reaped) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
  }
  ASSERT_TRUE(started) << "no progress line within 20 s: " << first;
  ASSERT_TRUE(WIFEXITED(status)) << first << rest;
  EXPECT_EQ(WEXITSTATUS(status), 130) << first << rest;
  EXPECT_TRUE(fs::exists(base + ".partial.exr"));
  EXPECT_TRUE(fs::exists(base + ".partial.png"));
  EXPECT_EQ(test::read_file(base + ".png"), complete);  // the previous complete image is untouched
  for (const auto& f : fs::directory_iterator(dir.path))
    EXPECT_EQ(f.path().string().find(".tmp."), std::string::npos) << f.path();
}

}  // namespace
}  // namespace nk
