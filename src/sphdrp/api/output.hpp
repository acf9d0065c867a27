#pragma once
// Writing results so that a reader never sees a mix or a torso: one file atomically, several
// files into a directory atomically, and the rules for an output directory (a new run never
// lands beside the files of an earlier one). The command line and the Python package both
// write through these (sphdrp._core.write_files, write_output).
//
// Output directories (`out` of `sphdrp duct` and `sphdrp paper`):
//  - a directory that does not exist is created; an existing empty directory is used;
//  - an existing non-empty directory is refused before anything runs, and nothing in it is
//    touched, unless `overwrite` is given: then its old contents are removed whole (the
//    directory itself stays) when the new run starts writing;
//  - a symbolic link is followed only when it points to a directory; a link to anything else
//    (or to nothing) is refused, as is any other existing non-directory;
//  - with `overwrite`, a directory that holds the current working directory is refused (it
//    would be emptied: `--out . --overwrite`).

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace sphdrp::api {

/// Writes `text` to `path` atomically (a temporary file in the same directory, then rename), or
/// to standard output when path is empty. An existing target that is not a regular file (a
/// directory, a FIFO, a device, a socket, or a symbolic link to one) is refused, not replaced.
/// A write error (a full disk, a closed pipe) throws sphdrp::invalid_input on parameter "out".
/// `durable`: the temporary is fsync'ed before the rename and the directory after it, so the
/// file survives a crash of the machine whole (checkpoints).
void write_output(const std::string& text, const std::string& path, bool durable = false);

/// Refuses, before anything runs, a file path write_output() would refuse (invalid_input on
/// "out"): its directory missing, an existing directory, FIFO, device or socket (or a link to
/// one). An empty path (standard output) passes.
void check_output_file(const std::string& path);

/// Refuses an output directory by the rules above, before anything runs: invalid_input on
/// parameter "out" ("'DIR' is not empty (...); ... `overwrite` ..."). Touches nothing.
void check_output_directory(const std::string& dir, bool overwrite);

/// Makes `dir` ready for a new run: checks it again (check_output_directory), creates it when
/// missing and, with `overwrite`, removes every entry in it. Throws invalid_input on "out".
void prepare_output_directory(const std::string& dir, bool overwrite);

/// Writes several files into directory `dir` under the rules above: all are first written into
/// a temporary directory inside `dir`; then (with `overwrite`) the old entries are removed and
/// the new files renamed in, in the order given (so the last one, e.g. summary.json, appears
/// last). Throws sphdrp::invalid_input on parameter "out"; leaves no temporary file.
void write_files_atomically(const std::string& dir, const std::vector<std::pair<std::string, std::string>>& files,
                            bool overwrite = false);

/// A file that grows while a run goes: created new (an existing file is an error), every
/// append() written through to the file at once (one write(2), no user-space buffer), so a run
/// stopped at any point leaves every row appended so far. Errors: invalid_input on "out".
class AppendedFile {
 public:
  explicit AppendedFile(const std::string& path);
  ~AppendedFile();
  AppendedFile(AppendedFile&& other) noexcept;
  AppendedFile& operator=(AppendedFile&& other) noexcept;
  AppendedFile(const AppendedFile&) = delete;
  AppendedFile& operator=(const AppendedFile&) = delete;

  void append(std::string_view text);
  /// Closes the file (also done by the destructor, which ignores errors).
  void close();
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace sphdrp::api
