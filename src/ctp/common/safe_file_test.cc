// Crash-safe output files: whole files replaced atomically, rows appended whole, links refused,
// failures named, folders locked against a second writer (common/safe_file.h).

#include "ctp/common/safe_file.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "ctp/common/text_file.h"
#include "ctp/common/testing/error_message.h"

namespace ctp {
namespace {

namespace fs = std::filesystem;

/// A fresh folder per test and process (a release and a sanitizer run may run at once).
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ctp_safe_file_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}


TEST(SafeFile, ReplacesTheWholeFileAndLeavesNoTemporaryFile) {
  const fs::path d = fresh_dir("replace");
  const fs::path f = d / "summary.md";
  for (int round = 0; round < 20; ++round) {
    const std::string text(static_cast<std::size_t>(round) * 7919 + 1, static_cast<char>('a' + round));
    write_file_atomic(f, text);
    EXPECT_EQ(read_text_file(f, "the test file", kMaxYamlBytes), text);
    EXPECT_EQ(entries(d), 1u) << "only the file itself: no temporary file left";
  }
}

TEST(SafeFile, RefusesALinkInAnOutputFolderAndFollowsANamedOne) {
  const fs::path d = fresh_dir("links");
  write_file_atomic(d / "target.txt", "old\n");
  fs::create_symlink(d / "target.txt", d / "link.txt");
  const std::string m = testing::error_message([&] { write_file_atomic(d / "link.txt", "new\n"); });
  EXPECT_NE(m.find((d / "link.txt").string() + ": is a symbolic link"), std::string::npos) << m;
  EXPECT_EQ(read_text_file(d / "target.txt", "t", kMaxYamlBytes), "old\n");
  write_file_atomic(d / "link.txt", "new\n", Links::follow);
  EXPECT_EQ(read_text_file(d / "target.txt", "t", kMaxYamlBytes), "new\n");
  EXPECT_TRUE(fs::is_symlink(d / "link.txt")) << "the link itself stays";
  EXPECT_NE(testing::error_message([&] { AppendFile a(d / "link.txt"); }).find("symbolic link"), std::string::npos);
}

// An output folder is never a link, nor reached through a link inside another output folder;
// the folders above it that are no output folders are the user's (followed); missing ones are
// created.
TEST(SafeFile, AnOutputFolderIsNoLinkNorReachedThroughOneInsideAnOutputFolder) {
  const fs::path d = fresh_dir("dir_links");
  fs::create_directories(d / "real");
  fs::create_symlink(d / "real", d / "out");
  const std::string m = testing::error_message([&] { make_output_dir(d / "out"); });
  EXPECT_EQ(m, "--out " + (d / "out").string() + ": is a symbolic link (to " + (d / "real").string() +
                   "); ctp writes an output folder only under its own name: give the folder itself, or another one");
  // A dangling link too, and nothing is created where it points.
  fs::create_symlink(d / "nowhere", d / "dangling");
  EXPECT_NE(testing::error_message([&] { make_output_dir(d / "dangling", "--json-dir"); }).find("--json-dir " + (d / "dangling").string() + ": is a symbolic link"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(d / "nowhere"));
  // Through a link above that is not inside an output folder (the user's own): created.
  make_output_dir(d / "out" / "a" / "b");
  EXPECT_TRUE(fs::is_directory(d / "real" / "a" / "b"));
  // DIR/episodes a link inside the output folder DIR (it holds a lock file): refused for any folder below.
  fs::create_directories(d / "sweep");
  { const DirLock lock(d / "sweep"); }
  fs::create_symlink(d / "real", d / "sweep" / "episodes");
  const std::string in = testing::error_message([&] { make_output_dir(d / "sweep" / "episodes" / "3"); });
  EXPECT_NE(in.find((d / "sweep" / "episodes").string() + " is a symbolic link inside the output folder " + (d / "sweep").string()),
            std::string::npos) << in;
  EXPECT_FALSE(fs::exists(d / "real" / "3")) << "refused before anything is created";
  // A file where the folder should be.
  write_file_atomic(d / "file", "x\n");
  EXPECT_NE(testing::error_message([&] { make_output_dir(d / "file"); }).find("not a folder"), std::string::npos);
  make_output_dir(d / "new" / "nested");
  EXPECT_TRUE(fs::is_directory(d / "new" / "nested"));
}

TEST(SafeFile, NamesTheFileWhenItCannotBeWritten) {
  const fs::path d = fresh_dir("errors");
  fs::create_directories(d / "sub");
  EXPECT_NE(testing::error_message([&] { write_file_atomic(d / "sub", "x"); }).find((d / "sub").string() + ": cannot write the file: it is a directory"),
            std::string::npos);
  EXPECT_NE(testing::error_message([&] { write_file_atomic(d / "no" / "such.txt", "x"); }).find((d / "no" / "such.txt").string()),
            std::string::npos);
  EXPECT_NE(testing::error_message([&] { AppendFile a(d / "missing.csv"); }).find("missing.csv"), std::string::npos);
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system: the full-disk cases are not run";
  // A device is written in place (never renamed over), and a full one is an error.
  const std::string full = testing::error_message<WriteError>([&] { write_file_atomic("/dev/full", std::string(100, 'x'), Links::follow); });
  EXPECT_NE(full.find("/dev/full: cannot write the file: No space left on device"), std::string::npos) << full;
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
  AppendFile a("/dev/full");
  EXPECT_NE(testing::error_message<WriteError>([&] { a.append("row\n"); }).find("/dev/full"), std::string::npos);
}

TEST(SafeFile, AppendsWholeRowsAndTruncatesOnlyTheCutTail) {
  const fs::path d = fresh_dir("append");
  const fs::path f = d / "episodes.csv";
  write_file_atomic(f, "header\n");
  {
    AppendFile a(f);
    for (int i = 0; i < 50; ++i) a.append("row " + std::to_string(i) + "\n");
    a.close();
  }
  std::string text = read_text_file(f, "t", kMaxYamlBytes);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 51);
  {
    AppendFile a(f);
    a.append("cut ro");  // as a kill in the middle of a row leaves it
  }
  const std::uint64_t whole = text.size();
  truncate_file(f, whole);
  EXPECT_EQ(read_text_file(f, "t", kMaxYamlBytes), text);
}

/// Runs `f` in a child process; its exit status (0 when f returned, 1 when it threw).
template <class F>
int in_child(F&& f) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    try {
      f();
    } catch (...) {
      ::_exit(1);
    }
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100;
}

TEST(SafeFile, ALockedFolderRefusesASecondWriterUntilTheFirstIsKilled) {
  const fs::path d = fresh_dir("lock");
  {
    const DirLock lock(d);
    const DirLock nested(d);  // the same process: shared
    EXPECT_EQ(in_child([&] { const DirLock other(d); }), 1) << "another process is refused";
  }
  EXPECT_EQ(in_child([&] { const DirLock other(d); }), 0) << "released when the holders end";
  // A holder killed with SIGKILL leaves no lock behind.
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t holder = ::fork();
  if (holder == 0) {
    const DirLock lock(d);
    char c = 'x';
    (void)::write(ready[1], &c, 1);
    ::pause();
    ::_exit(0);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  EXPECT_EQ(in_child([&] { const DirLock other(d); }), 1);
  ::kill(holder, SIGKILL);
  ::waitpid(holder, nullptr, 0);
  EXPECT_EQ(in_child([&] { const DirLock other(d); }), 0);
  ::close(ready[0]);
  ::close(ready[1]);
}

TEST(SafeFile, TheRefusalNamesTheFolder) {
  const fs::path d = fresh_dir("lock_message");
  int to_parent[2];
  ASSERT_EQ(::pipe(to_parent), 0);
  const DirLock lock(d);
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::string m = testing::error_message([&] { const DirLock other(d); });
    (void)::write(to_parent[1], m.data(), m.size());
    ::_exit(0);
  }
  ::close(to_parent[1]);
  std::string m;
  char buf[512];
  for (ssize_t n; (n = ::read(to_parent[0], buf, sizeof buf)) > 0;) m.append(buf, static_cast<std::size_t>(n));
  ::waitpid(pid, nullptr, 0);
  ::close(to_parent[0]);
  EXPECT_NE(m.find("--out " + d.string() + ": another ctp command is writing this folder"), std::string::npos) << m;
}

TEST(SafeFile, TakingTheLockRemovesTheTemporaryFilesOfKilledWriters) {
  const fs::path d = fresh_dir("stale");
  const pid_t gone = 0x3fffffff;  // above any pid_max: no such process
  write_file_atomic(d / (".episodes.csv.tmp." + std::to_string(gone) + ".3"), "stale");
  write_file_atomic(d / (".summary.md.tmp." + std::to_string(::getpid()) + ".0"), "a live writer's");
  write_file_atomic(d / "keep.tmp.1.2", "not a temporary name of ctp");
  const DirLock lock(d);
  EXPECT_FALSE(fs::exists(d / (".episodes.csv.tmp." + std::to_string(gone) + ".3")));
  EXPECT_TRUE(fs::exists(d / (".summary.md.tmp." + std::to_string(::getpid()) + ".0")));
  EXPECT_TRUE(fs::exists(d / "keep.tmp.1.2"));
}

}  // namespace
}  // namespace ctp
