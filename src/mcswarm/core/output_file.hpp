// Output files that are complete or absent, never partial or silently lost.
//
// Every file mcswarm writes for a user (CSV, SVG, TOML, Markdown) goes through here, so that a
// full disk, a missing permission or an I/O error is an Error naming the file and the reason, and
// nothing half-written is left behind:
//
//  * a regular file (or a path that does not exist yet) is written to a temporary file in the same
//    directory (".<name>.tmp.<pid>.<n>"), every write checked, closed with the close checked, and
//    renamed over the target; a reader sees the old file or the whole new one. On any failure the
//    temporary is removed and the target is untouched. A symbolic link is followed: its target is
//    replaced, the link stays.
//  * a path that exists and is not a regular file (/dev/stdout, /dev/full, a pipe) cannot be
//    replaced, so it is written in place, with the same checks (writing to /dev/full fails).
//
// `prepare_output_file` and `prepare_output_directory` check an output path before any work starts
// (a long run must not end in "cannot write --out"): not a directory (or not a file), parent
// folders created, and a new file can be created there.
//
// Error kinds (core/error.hpp): a path that cannot be an output at all (an existing directory given
// for a file) is a usage error; everything the file system refuses is a runtime error.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace mcswarm {

/// One output file being written. Construct, write() any number of times, commit(). Destroying it
/// without commit() (an exception on the way) removes the temporary and leaves the target as it was.
class OutputFile {
 public:
  /// Opens `path` for writing. `what` names the file in messages, e.g. "--out file" (default
  /// "output file"). Throws Error if the file cannot be created.
  explicit OutputFile(std::filesystem::path path, std::string what = {});
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile();

  /// Appends `bytes`; throws Error on a failed write (e.g. no space left on the device).
  void write(std::string_view bytes);
  /// Closes the file (checked) and moves it into place. Throws Error on failure.
  void commit();

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  [[noreturn]] void fail_io(std::string_view action, int error_number);
  void discard() noexcept;

  std::filesystem::path path_;       ///< what the user asked for
  std::filesystem::path target_;     ///< path_ with symbolic links resolved
  std::filesystem::path temporary_;  ///< empty when writing in place
  std::string what_;
  int fd_ = -1;
};

/// Writes `contents` to `path` as one OutputFile (see above).
void write_file_atomically(const std::filesystem::path& path, std::string_view contents, std::string_view what = {});

/// Before any work: checks that `path` can become an output file. Fails (usage) if it is an
/// existing directory; creates its parent folders; fails (runtime) if they cannot be created or no
/// file can be created in them, or an existing non-regular target cannot be opened for writing.
void prepare_output_file(const std::filesystem::path& path, std::string_view what);

/// Before any work: creates the folder `path` (and its parents) and checks that files can be
/// created in it. Fails (usage) if it exists and is not a folder, (runtime) if it cannot be made
/// or written.
void prepare_output_directory(const std::filesystem::path& path, std::string_view what);

}  // namespace mcswarm
