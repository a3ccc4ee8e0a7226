#include "mcswarm/core/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <system_error>

#include "mcswarm/core/error.hpp"

namespace mcswarm {
namespace {

std::string describe(std::string_view what) { return what.empty() ? std::string("output file") : std::string(what); }

std::string errno_text(int error_number) { return std::error_code(error_number, std::generic_category()).message(); }

// A name no other writer uses: the process id and a counter, in the target's directory.
std::filesystem::path temporary_name(const std::filesystem::path& target) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path directory = target.has_parent_path() ? target.parent_path() : ".";
  return directory / fmt::format(".{}.tmp.{}.{}", target.filename().string(), ::getpid(), counter.fetch_add(1));
}

// The file the path names, following symbolic links (a dangling link names its target).
std::filesystem::path resolved(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_symlink(path, error)) return path;
  std::filesystem::path target = std::filesystem::read_symlink(path, error);
  if (error) return path;
  return target.is_absolute() ? target : path.parent_path() / target;
}

// Creates `temporary` exclusively; returns the descriptor or -1 with errno set.
int create_exclusive(const std::filesystem::path& temporary) {
  int fd = -1;
  do {
    fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  } while (fd < 0 && errno == EINTR);
  return fd;
}

}  // namespace

OutputFile::OutputFile(std::filesystem::path path, std::string what)
    : path_(std::move(path)), target_(resolved(path_)), what_(describe(what)) {
  if (path_.empty()) fail("{}: empty file name", what_);
  struct stat info {};
  const bool exists = ::stat(target_.c_str(), &info) == 0;
  if (exists && S_ISDIR(info.st_mode)) fail("{} '{}' is a directory", what_, path_.string());
  if (exists && !S_ISREG(info.st_mode)) {
    // A device, a pipe or a socket: written in place.
    do {
      fd_ = ::open(target_.c_str(), O_WRONLY | O_CLOEXEC);
    } while (fd_ < 0 && errno == EINTR);
    if (fd_ < 0) fail_io("cannot open it for writing", errno);
    return;
  }
  for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
    temporary_ = temporary_name(target_);
    fd_ = create_exclusive(temporary_);
    if (fd_ < 0 && errno != EEXIST) {
      const int error_number = errno;
      temporary_.clear();
      fail_io("cannot create a file there", error_number);
    }
  }
  if (fd_ < 0) {
    temporary_.clear();
    fail_io("cannot create a file there", EEXIST);
  }
}

OutputFile::~OutputFile() { discard(); }

void OutputFile::discard() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!temporary_.empty()) ::unlink(temporary_.c_str());
  temporary_.clear();
}

void OutputFile::fail_io(std::string_view action, int error_number) {
  discard();
  fail_runtime("{} '{}': {}: {}", what_, path_.string(), action, errno_text(error_number));
}

void OutputFile::write(std::string_view bytes) {
  if (fd_ < 0) fail_runtime("{} '{}' is already closed", what_, path_.string());
  while (!bytes.empty()) {
    const ssize_t written = ::write(fd_, bytes.data(), bytes.size());
    if (written < 0) {
      if (errno == EINTR) continue;
      fail_io("cannot write", errno);
    }
    bytes.remove_prefix(static_cast<std::size_t>(written));
  }
}

void OutputFile::commit() {
  if (fd_ < 0) fail_runtime("{} '{}' is already closed", what_, path_.string());
  const int fd = fd_;
  fd_ = -1;
  // close() is where some file systems (NFS, quotas) report a failed write; EINTR still closes.
  if (::close(fd) != 0 && errno != EINTR) fail_io("cannot write", errno);
  if (temporary_.empty()) return;
  if (::rename(temporary_.c_str(), target_.c_str()) != 0) fail_io("cannot move the finished file into place", errno);
  temporary_.clear();
}

void write_file_atomically(const std::filesystem::path& path, std::string_view contents, std::string_view what) {
  OutputFile file(path, std::string(what));
  file.write(contents);
  file.commit();
}

void prepare_output_file(const std::filesystem::path& path, std::string_view what) {
  const std::string name = describe(what);
  if (path.empty()) fail("{}: empty file name", name);
  const std::filesystem::path target = resolved(path);
  std::error_code error;
  const auto status = std::filesystem::status(target, error);
  if (std::filesystem::is_directory(status)) fail("{} '{}' is a directory", name, path.string());
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    OutputFile probe(path, name);  // opens the device or pipe; nothing is written
    return;
  }
  if (target.has_parent_path()) {
    std::filesystem::create_directories(target.parent_path(), error);
    if (error) fail_runtime("cannot create the folder '{}' for {} '{}': {}", target.parent_path().string(), name,
                            path.string(), error.message());
  }
  OutputFile probe(path, name);  // creates a temporary in the target's folder, removed again
}

void prepare_output_directory(const std::filesystem::path& path, std::string_view what) {
  const std::string name = what.empty() ? std::string("output folder") : std::string(what);
  if (path.empty()) fail("{}: empty folder name", name);
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (std::filesystem::exists(status) && !std::filesystem::is_directory(status))
    fail("{} '{}' exists and is not a folder", name, path.string());
  std::filesystem::create_directories(path, error);
  if (error) fail_runtime("cannot create {} '{}': {}", name, path.string(), error.message());
  OutputFile probe(path / ".mcswarm-write-test", name);  // checks that files can be created there
}

}  // namespace mcswarm
