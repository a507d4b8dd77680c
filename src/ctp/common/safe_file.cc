#include "ctp/common/safe_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <map>
#include <mutex>
#include <utility>
#include <vector>

namespace ctp {

namespace fs = std::filesystem;

namespace {

/// The error for errno `err` while `doing` something to `path`: WriteError when the device failed
/// (the disk is full, an I/O error), InvalidInputError when the path cannot be written.
[[noreturn]] void fail(const fs::path& path, int err, std::string_view doing = "write") {
  std::string why = std::strerror(err);
  if (err == ELOOP) why = "it is a symbolic link (ctp does not write through links in an output folder)";
  if (err == ENOSPC || err == EDQUOT) why += " (the disk is full)";
  const std::string what = path.string() + ": cannot " + std::string(doing) + " the file: " + why;
  if (err == ENOSPC || err == EDQUOT || err == EIO || err == EFBIG) throw WriteError(what);
  throw InvalidInputError(what);
}

/// write(2) of all of `data`; 0 or the errno of the failed write.
int write_all(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t w = ::write(fd, data.data(), data.size());
    if (w < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (w == 0) return EIO;
    data.remove_prefix(static_cast<std::size_t>(w));
  }
  return 0;
}

/// fsync of the folder holding `path`, so that a rename survives a power cut. File systems that
/// cannot sync a folder (EINVAL) are let be.
void sync_dir_of(const fs::path& path) {
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  const int err = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  if (err != 0 && err != EINVAL && err != EROFS) fail(dir, err, "flush the folder of");
}

constexpr std::string_view kTempTag = ".tmp.";

fs::path temp_path_for(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  // Built by appends (GCC 12 warns falsely on a chain of operator+ here: -Wrestrict).
  std::string name(".");
  name.append(path.filename().string());
  name.append(kTempTag);
  name.append(std::to_string(::getpid()));
  name.push_back('.');
  name.append(std::to_string(counter.fetch_add(1)));
  return path.parent_path() / name;
}

/// A target that is not a regular file (a pipe, a terminal, /dev/null, /dev/full): written in place.
void write_in_place(const fs::path& path, std::string_view text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0) fail(path, errno, "open");
  int err = write_all(fd, text);
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) fail(path, err);
}

/// The temporary file's bytes written, flushed and closed; the file removed on a failure.
void write_temp(const fs::path& temp, const fs::path& path, std::string_view text) {
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) fail(path, errno, "create");
  int err = write_all(fd, text);
  if (err == 0 && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) {
    ::unlink(temp.c_str());
    fail(path, err);
  }
}

}  // namespace

void refuse_link(const fs::path& path) {
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(path, ec))) {
    throw InvalidInputError(path.string() + ": is a symbolic link; ctp does not write through links in an output folder "
                            "(remove the link or use another folder)");
  }
}

namespace {

[[noreturn]] void refuse_dir(const fs::path& dir, std::string_view option, const std::string& why) {
  throw InvalidInputError(std::string(option) + " " + dir.string() + ": " + why);
}

bool is_link(const fs::path& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 && S_ISLNK(st.st_mode);
}

/// A folder of an output folder's path that is a link inside another output folder (one holding
/// the lock file of a ctp command) is refused: ctp would write through it.
void refuse_links_in_output_folders(const fs::path& dir, std::string_view option) {
  const fs::path full = fs::absolute(dir).lexically_normal();
  for (fs::path p = full; p.has_relative_path(); p = p.parent_path()) {
    const fs::path parent = p.parent_path();
    struct stat st {};
    if (is_link(p) && ::lstat((parent / ".ctp.lock").c_str(), &st) == 0) {
      refuse_dir(dir, option, p.string() + " is a symbolic link inside the output folder " + parent.string() +
                                  "; ctp does not write through links in an output folder (remove the link or use another folder)");
    }
  }
}

}  // namespace

void make_output_dir(const fs::path& dir, std::string_view option) {
  if (dir.empty()) refuse_dir(dir, option, "expected a folder name");
  if (is_link(dir)) {
    std::error_code ec;
    const fs::path target = fs::read_symlink(dir, ec);
    refuse_dir(dir, option, "is a symbolic link" + (ec ? std::string() : " (to " + target.string() + ")") +
                                "; ctp writes an output folder only under its own name: give the folder itself, or another one");
  }
  refuse_links_in_output_folders(dir, option);
  // The missing folders, outermost first; mkdir creates each or fails (a link there: EEXIST).
  std::vector<fs::path> missing;
  const fs::path full = fs::absolute(dir).lexically_normal();
  for (fs::path p = full; p.has_relative_path(); p = p.parent_path()) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) == 0) break;
    missing.push_back(p);
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (::mkdir(it->c_str(), 0777) != 0 && errno != EEXIST) {
      refuse_dir(dir, option, "cannot create the output directory " + it->string() + ": " + std::strerror(errno));
    }
    if (is_link(*it)) refuse_dir(dir, option, it->string() + " is a symbolic link (made while ctp created the folder)");
  }
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) refuse_dir(dir, option, "cannot create the output directory: not a folder");
}

void write_file_atomic(const fs::path& given, std::string_view text, Links links) {
  std::error_code ec;
  const bool link = fs::is_symlink(fs::symlink_status(given, ec));
  if (link && links == Links::refuse) refuse_link(given);
  const fs::file_status st = fs::status(given, ec);  // of the link's target
  if (fs::is_directory(st)) throw InvalidInputError(given.string() + ": cannot write the file: it is a directory");
  if (fs::exists(st) && !fs::is_regular_file(st)) return write_in_place(given, text);  // /dev/stdout, a pipe
  // A named link to a file: the temporary file goes beside the target, which the rename replaces.
  std::error_code resolve;
  const fs::path path = link ? fs::weakly_canonical(given, resolve) : given;
  if (resolve) fail(given, resolve.value(), "resolve the link of");
  const fs::path temp = temp_path_for(path);
  write_temp(temp, given, text);
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    fail(given, err, "rename into place");
  }
  sync_dir_of(path);
}

AppendFile::AppendFile(fs::path path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_NOFOLLOW | O_CLOEXEC);
  if (fd_ < 0) fail(path_, errno, "open");
}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);
}

void AppendFile::append(std::string_view row) {
  const off_t before = ::lseek(fd_, 0, SEEK_END);
  if (before < 0) fail(path_, errno, "append to");
  int err = write_all(fd_, row);
  if (err == 0 && ::fsync(fd_) != 0) err = errno;
  if (err != 0) {
    (void)::ftruncate(fd_, before);  // only this row's bytes: the rows before stay whole
    fail(path_, err, "append to");
  }
}

void AppendFile::close() {
  const int fd = std::exchange(fd_, -1);
  if (fd >= 0 && ::close(fd) != 0) fail(path_, errno, "close");
}

void truncate_file(const fs::path& path, std::uint64_t size) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) fail(path, errno, "open");
  int err = ::ftruncate(fd, static_cast<off_t>(size)) == 0 ? 0 : errno;
  if (err == 0 && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) fail(path, err, "repair");
}

namespace {

/// The folders this process holds locked: (device, inode) of the lock file -> its descriptor and
/// how many DirLocks share it.
std::mutex& registry_mutex() {
  static std::mutex mu;
  return mu;
}

struct HeldLocks {
  pid_t pid = 0;  ///< the process the entries belong to
  std::map<std::pair<std::uint64_t, std::uint64_t>, std::pair<int, int>> held;
};
/// The registry (call with registry_mutex() held). A child made by fork() starts without locks of its own (its
/// copies of the parent's descriptors are closed: the parent's lock is not the child's).
HeldLocks& held_locks() {
  static HeldLocks h;
  if (h.pid != ::getpid()) {
    for (const auto& [key, entry] : h.held) ::close(entry.first);
    h.held.clear();
    h.pid = ::getpid();
  }
  return h;
}

/// Removes the temporary files (`.NAME.tmp.PID.N`) of writers that are no longer running.
void remove_stale_temps(const fs::path& dir) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const auto tag = name.rfind(kTempTag);
    if (name.empty() || name[0] != '.' || tag == std::string::npos) continue;
    const std::string rest = name.substr(tag + kTempTag.size());
    const auto dot = rest.find('.');
    if (dot == std::string::npos || dot == 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(rest.c_str(), &end, 10);
    if (end != rest.c_str() + dot || pid <= 0) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // its writer may still run
    std::error_code rm;
    fs::remove(e.path(), rm);
  }
}

}  // namespace

DirLock::DirLock(const fs::path& dir, std::string_view option) {
  const fs::path f = dir / ".ctp.lock";
  const int fd = ::open(f.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) fail(f, errno, "create the lock");
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    fail(f, err, "lock");
  }
  dev_ = st.st_dev;
  ino_ = st.st_ino;
  std::lock_guard guard(registry_mutex());
  HeldLocks& h = held_locks();
  if (const auto it = h.held.find({dev_, ino_}); it != h.held.end()) {
    ::close(fd);
    ++it->second.second;
    return;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd);
    if (err == EWOULDBLOCK) {
      throw InvalidInputError(std::string(option) + " " + dir.string() + ": another ctp command is writing this folder (it holds " +
                              f.string() + "); wait for it to end or use another " + std::string(option));
    }
    fail(f, err, "lock");
  }
  h.held.emplace(std::make_pair(dev_, ino_), std::make_pair(fd, 1));
  remove_stale_temps(dir);
}

DirLock::~DirLock() {
  std::lock_guard guard(registry_mutex());
  HeldLocks& h = held_locks();
  const auto it = h.held.find({dev_, ino_});
  if (it == h.held.end()) return;
  if (--it->second.second == 0) {
    ::close(it->second.first);  // closing the descriptor releases the flock
    h.held.erase(it);
  }
}

}  // namespace ctp
