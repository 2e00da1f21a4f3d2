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
#include <set>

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
  // The output folder inside the mount: it is swapped with a staging sibling, which must be on the tmpfs too.
  const std::string out = dir_ + "/out";
  const Outcome small = run_tool(compile + out + " --angles 8");  // the small set fits
  ASSERT_EQ(small.status, 0) << small.output;
  const auto before = snapshot(out);
  const Outcome r = run_tool(compile + out);  // the full one does not
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
  EXPECT_EQ(snapshot(out), before);  // byte for byte, and no temporaries left behind
  // No staging folder beside it: only the folder and nkc's cache (lib/nkc/material_cache.h), with no temporaries.
  std::set<std::string> beside;
  for (const auto& e : fs::directory_iterator(dir_)) beside.insert(e.path().filename().string());
  EXPECT_EQ(beside, (std::set<std::string>{"out", "out.nkc-cache"}));
  for (const auto& e : fs::directory_iterator(out + ".nkc-cache"))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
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

// Nothing of a compile in `dir` but the folder itself: no temporary inside it, no staging folder beside it.
void expect_no_temporaries(const std::string& out) {
  for (const auto& f : fs::directory_iterator(out))
    EXPECT_EQ(f.path().filename().string().find(".tmp."), std::string::npos) << f.path();
  for (const auto& f : fs::directory_iterator(fs::path(out).parent_path())) {
    const std::string name = f.path().filename().string();
    EXPECT_TRUE(name.find(".tmp.") == std::string::npos && name.find(".old.") == std::string::npos) << f.path();
  }
}

// A coated entry whose film cannot be compiled fails its material: every failure reported, exit 1, nothing
// written (the previous outputs byte for byte), no temporaries. Before, nkc printed "compiled coated", then
// crashed in rough_csv on the half-built material, leaving *.tmp.* files.
void expect_film_failure(const std::string& name, const std::string& film_json, const std::string& message,
                         const std::function<void(const test::ScratchDir&)>& prepare = {}) {
  REQUIRE_DATA();
  const test::ScratchDir dir("film_" + name);
  if (prepare) prepare(dir);
  const std::string out = dir / "out";
  ASSERT_EQ(run_tool(nkc_gold(dir, "--angles 16 --out " + out)).status, 0);
  const auto before = snapshot(out);
  const std::string catalog = test::write_file(
      dir, "coated.json",
      R"({"materials": [{"name": "gold", "dataset": "nk/freesnell/au.nk"}, {"name": "unobtainium", "dataset": "nk/freesnell/deleted.nk"},
          {"name": "coated", "dataset": "nk/freesnell/ti.nk", "film": )" +
          film_json + "}]}");
  const Outcome r = run_tool(std::string(NKC_EXE) + " compile --angles 16 --catalog " + catalog + " --cie " +
                             NKC_SOURCE_DIR + "/cie/catalog.json --out " + out);
  EXPECT_EQ(r.status, 1) << r.output;
  const size_t line = r.output.find("nkc: error: coated: ");  // the file as found: a path of this machine
  ASSERT_NE(line, std::string::npos) << r.output;
  EXPECT_NE(r.output.substr(line, r.output.find('\n', line) - line).find(message), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("nkc: error: unobtainium: nk/freesnell/deleted.nk: not found"), std::string::npos)
      << r.output;  // every failure, not only the first
  EXPECT_NE(r.output.find("2 of 3 materials failed; nothing was written"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("compiled coated"), std::string::npos) << r.output;
  EXPECT_EQ(snapshot(out), before);
  expect_no_temporaries(out);
}

TEST(Faults, MissingFilmDatasetFailsItsMaterial) {
  expect_film_failure("missing", R"({"dataset": "nk/refractiveindex/missing.yml", "thickness_nm": [0, 300]})",
                      "nk/refractiveindex/missing.yml: not found in the data search path");
}

TEST(Faults, FilmDatasetOutsideTheDataRootThatIsNoDataset) {
  const std::string outside = fs::temp_directory_path() / ("nkc_test_outside_" + std::to_string(::getpid()));
  expect_film_failure("outside", R"({"dataset": ")" + outside + R"(/notes.txt"})",
                      outside + "/notes.txt: unknown dataset format", [&](const test::ScratchDir&) {
                        fs::create_directories(outside);
                        test::write_file(outside, "notes.txt", "not a dataset\n");
                      });
  fs::remove_all(outside);
}

TEST(Faults, UnparsableFilmDatasetFailsItsMaterial) {
  expect_film_failure("unparsable", R"({"dataset": "film.yml"})", "film.yml:4: expected 3 numbers per row, got 2",
                      [](const test::ScratchDir& dir) {
                        test::write_file(dir, "film.yml",
                                         "DATA:\n  - type: tabulated nk\n    data: |\n        0.5 oops\n");
                      });
}

// A film measured over 496-620 nm only: its resampling onto 380-850 nm fails (extrapolation is an error).
TEST(Faults, FilmDatasetNotCoveringTheGridFailsItsMaterial) {
  expect_film_failure("short", R"({"dataset": "short.nk"})",
                      "short.nk: covers 495.94-619.92 nm but 360-830 nm is needed", [](const test::ScratchDir& dir) {
                        test::write_file(dir, "short.nk", "; a short film\n eV\tn\tk\n2.0\t1.5\t0.0\n2.5\t1.5\t0.0\n");
                      });
}

// Every option of nkc compile outside its range: refused before anything is compiled, naming the option and
// the range, exit code non-zero, the output folder not even created.
TEST(Faults, CompileOptionsOutOfRangeAreRefusedNamingTheRange) {
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases{
      {"--angles 1", "--angles: expected an integer from 2 to 1048576, got 1"},
      {"--angles 2000000", "--angles: expected an integer from 2 to 1048576, got 2000000"},
      {"--rough-size 1,32", "--rough-size: expected an integer from 2 to 512, got 1"},
      {"--rough-size 32,100000", "--rough-size: expected an integer from 2 to 512, got 100000"},
      {"--step 0.01", "--step: expected a number from 0.1 to 470, got 0.01"},
      {"--step 1000", "--step: expected a number from 0.1 to 470, got 1000"},
      {"--step 7", "--step must divide 470 nm"},
      {"--ambient-ior 0", "--ambient-ior: expected a positive number, got 0"},
      {"--ambient-ior 100", "--ambient-ior: expected a number from 0 to 10, got 100"},
      {"--threads -1", "--threads: expected an integer from 0 to 4096, got -1"},
      {"--threads 100000", "--threads: expected an integer from 0 to 4096, got 100000"},
      {"--param sine", "--param: unknown angle parametrisation 'sine': expected uniform-cos-theta (cos) or uniform-theta (theta)"},
      {"--space adobe", "--space: adobe not in {srgb,rec2020,acescg}"},
      {"--interpolate cubic", "--interpolate: unknown interpolation 'cubic': expected linear-in-wavelength (wavelength) or linear-in-energy (energy)"},
      {"--extrapolate linear", "--extrapolate: unknown extrapolation 'linear': expected none or clamp"},
      {"--illuminant F2", "F2"},
      {"--depfile /nonexistent/folder/x.d", "--depfile: folder /nonexistent/folder does not exist"},
      {"--data-dir /nonexistent/data", "--data-dir: Directory does not exist: /nonexistent/data"},
      {"--catalog /nonexistent/catalog.json", "/nonexistent/catalog.json: cannot open file for reading"},
      {"--cie /nonexistent/cie.json", "/nonexistent/cie.json: cannot open file for reading"},
  };
  const test::ScratchDir dir("options");
  for (const Case& c : cases) {
    const bool catalogs = c.args.rfind("--catalog", 0) == 0 || c.args.rfind("--cie", 0) == 0;  // instead of gold's
    const std::string args = "--out " + dir / "out " + c.args;
    const Outcome r = run_tool(catalogs ? std::string(NKC_EXE) + " compile " + args : nkc_gold(dir, args));
    EXPECT_NE(r.status, 0) << c.args;
    EXPECT_NE(r.status, 139) << c.args;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir / "out")) << c.args;
  }
}

// A catalog whose tables would take more than a few GB (here 100 metals at a million angles) is refused
// before anything is compiled, saying how much and which options to lower.
TEST(Faults, ACompileAskingForTooMuchMemoryIsRefused) {
  const test::ScratchDir dir("too_big");
  nlohmann::json catalog = {{"materials", nlohmann::json::array()}};
  for (int i = 0; i < 100; ++i)
    catalog["materials"].push_back({{"name", "gold" + std::to_string(i)}, {"dataset", "nk/freesnell/au.nk"}});
  const std::string path = test::write_file(dir, "big.json", catalog.dump());
  const Outcome r =
      run_tool(std::string(NKC_EXE) + " compile --catalog " + path + " --angles 1048576 --out " + dir / "out");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("big.json: 100 materials at --angles 1048576 and --rough-size 32,32 would need about 5.0 "
                          "GB of tables, above the 4 GB nkc allows"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("compiled"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// What a killed run leaves (a staging folder beside the outputs, old-style temporaries inside them) is
// removed by the next run, even one that fails; a live process's staging folder is left alone.
TEST(Faults, StaleTemporariesOfAKilledRunAreRemoved) {
  REQUIRE_DATA();
  const test::ScratchDir dir("stale");
  const std::string out = dir / "out";
  ASSERT_EQ(run_tool(nkc_gold(dir, "--angles 16 --out " + out)).status, 0);
  const auto before = snapshot(out);
  const pid_t dead = 999999999;  // above Linux's largest pid: no such process
  fs::create_directories(out + ".tmp." + std::to_string(dead));
  test::write_file(out + ".tmp." + std::to_string(dead), "gold.h", "half");
  test::write_file(out, "gold.h.tmp." + std::to_string(dead), "half");
  fs::create_directories(out + ".tmp." + std::to_string(::getpid()));                   // a live one: this test's
  const Outcome r = run_tool(nkc_gold(dir, "--angles 16 --out " + out + " --step 7"));  // fails after the parse
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_FALSE(fs::exists(out + ".tmp." + std::to_string(dead)));
  EXPECT_TRUE(fs::exists(out + ".tmp." + std::to_string(::getpid())));
  fs::remove(out + ".tmp." + std::to_string(::getpid()));
  EXPECT_EQ(snapshot(out), before);
  expect_no_temporaries(out);
}

// nkc with its output silenced, as a child; pid as nkc's (sh execs it).
pid_t launch(const std::string& command) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(126);
    execl("/bin/sh", "sh", "-c", ("exec " + command).c_str(), nullptr);
    _exit(127);
  }
  return pid;
}

// Waits (up to 20 s) until nkc `pid` has begun writing (its staging folder beside `out` exists); false if it
// exited first.
bool wait_for_staging(pid_t pid, const std::string& out) {
  const std::string stage = out + ".tmp." + std::to_string(pid);
  for (int i = 0; i < 200000; ++i) {
    if (fs::exists(stage)) return true;
    int status;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    ::usleep(100);
  }
  return false;
}

// SIGKILL at many points of nkc's writes (from the staging folder's creation to past the swap): the folder
// then holds exactly the old outputs or exactly the new (a user's own file kept either way), never a mix,
// never a temporary; the next run clears the staging folder a kill left beside it.
TEST(Faults, KilledDuringItsWritesTheFolderIsOldOrNew) {
  REQUIRE_DATA();
  const test::ScratchDir dir("killed");
  const std::string out = dir / "out", fresh = dir / "fresh";
  const std::string old_run = nkc_gold(dir, "--angles 8 --out " + out),
                    new_run = nkc_gold(dir, "--angles 16 --out " + out);
  ASSERT_EQ(run_tool(nkc_gold(dir, "--angles 16 --out " + fresh)).status, 0);  // what the new outputs are
  ASSERT_EQ(run_tool(old_run).status, 0);
  test::write_file(out, "notes.txt", "a user's own file\n");
  const auto old_set = snapshot(out);
  auto new_set = snapshot(fresh);
  new_set["notes.txt"] = "a user's own file\n";
  ASSERT_NE(old_set, new_set);
  // How long the writes take, staging folder to exit, unkilled.
  const pid_t probe = launch(new_run);
  ASSERT_TRUE(wait_for_staging(probe, out));
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  ::waitpid(probe, &status, 0);
  const double writes_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(snapshot(out), new_set);
  ASSERT_EQ(run_tool(old_run).status, 0);
  int saw_old = 0, saw_new = 0;
  // Kills spread over 0 to 1.2 times the writes, and later while none has come after the swap yet: on a loaded
  // machine a run's writes may take several times the probe's.
  for (int k = 0; k <= 12 || (saw_new == 0 && k <= 80); ++k) {
    const pid_t pid = launch(new_run);
    if (wait_for_staging(pid, out)) {
      ::usleep(static_cast<useconds_t>(writes_us * k / 10));
      ::kill(pid, SIGKILL);
    }
    ::waitpid(pid, &status, 0);
    const auto now = snapshot(out);
    EXPECT_TRUE(now == old_set || now == new_set) << "killed " << k << "/10 of the writes in: a mix";
    saw_old += now == old_set, saw_new += now == new_set;
    for (const auto& f : fs::directory_iterator(out))
      EXPECT_EQ(f.path().filename().string().find(".tmp."), std::string::npos) << f.path();
    if (now == new_set) {  // back to the old set for the next kill
      ASSERT_EQ(run_tool(old_run).status, 0);
      ASSERT_EQ(snapshot(out), old_set);
    }
  }
  EXPECT_GT(saw_old, 0);  // kills before the swap
  EXPECT_GT(saw_new, 0);  // and after it
  RecordProperty("kills_before_swap", saw_old), RecordProperty("kills_after_swap", saw_new);
  ASSERT_EQ(run_tool(new_run).status, 0);
  EXPECT_EQ(snapshot(out), new_set);
  expect_no_temporaries(out);
}

}  // namespace
}  // namespace nk
