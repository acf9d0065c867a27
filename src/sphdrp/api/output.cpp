#include "sphdrp/api/output.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string_view>
#include <utility>
#include <vector>

#include "sphdrp/common/errors.hpp"

namespace sphdrp::api {

namespace fs = std::filesystem;

namespace {

void write_all(int fd, std::string_view text, const std::string& what) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw invalid_input("out", fmt::format("cannot write '{}': {}", what, std::strerror(errno)));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

/// Writes text to a fresh temporary file in `dir` and returns its path.
fs::path write_temp(const fs::path& dir, const std::string& stem, const std::string& text, bool durable = false) {
  std::string tmpl = (dir / ("." + stem + ".tmp-XXXXXX")).string();
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  const int fd = ::mkstemp(buf.data());
  if (fd < 0)
    throw invalid_input("out", fmt::format("cannot create a file in '{}': {}", dir.string(), std::strerror(errno)));
  const fs::path tmp(buf.data());
  try {
    write_all(fd, text, tmp.string());
    if (::fchmod(fd, 0644) != 0) { /* keep mkstemp's 0600 if chmod fails */
    }
    if (durable && ::fsync(fd) != 0)
      throw invalid_input("out", fmt::format("cannot sync '{}': {}", tmp.string(), std::strerror(errno)));
    if (::close(fd) != 0)
      throw invalid_input("out", fmt::format("cannot close '{}': {}", tmp.string(), std::strerror(errno)));
  } catch (...) {
    ::close(fd);
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  return tmp;
}

fs::path parent_dir(const fs::path& p) {
  const fs::path d = p.parent_path();
  return d.empty() ? fs::path(".") : d;
}

}  // namespace

namespace {

const char* kind_of(const fs::file_status& st) {
  switch (st.type()) {
    case fs::file_type::directory:
      return "a directory";
    case fs::file_type::fifo:
      return "a FIFO";
    case fs::file_type::character:
      return "a character device";
    case fs::file_type::block:
      return "a block device";
    case fs::file_type::socket:
      return "a socket";
    case fs::file_type::regular:
      return "a regular file";
    default:
      return "neither a regular file nor a directory";
  }
}

/// Whether `inner` is `outer` or lies inside it (both absolute and canonical).
bool inside(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

}  // namespace

void check_output_file(const std::string& path) {
  if (path.empty()) return;
  const fs::path target(path);
  const fs::path dir = parent_dir(target);
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw invalid_input("out", fmt::format("directory '{}' does not exist", dir.string()));
  if (fs::is_directory(target, ec))
    throw invalid_input("out", fmt::format("'{}' is a directory; give a file name", path));
  // Renaming over a symbolic link replaces the link (not its target) by a regular file: refuse
  // it, dangling or not, instead of destroying it.
  if (fs::is_symlink(fs::symlink_status(target, ec)))
    throw invalid_input("out", fmt::format("'{}' is a symbolic link; it is not replaced (give the file itself, or "
                                           "another name)",
                                           path));
  // Renaming over a FIFO or a device (or a link to one) would replace it by a regular file:
  // refuse instead (the output is for files; omit `out` for standard output).
  if (const fs::file_status st = fs::status(target, ec); fs::exists(st) && !fs::is_regular_file(st))
    throw invalid_input("out", fmt::format("'{}' is {}, not a regular file; it is not replaced", path, kind_of(st)));
}

void write_output(const std::string& text, const std::string& path, bool durable) {
  if (path.empty()) {
    errno = 0;
    const std::size_t n = std::fwrite(text.data(), 1, text.size(), stdout);
    if (n != text.size() || std::fflush(stdout) != 0)
      throw invalid_input(
          "out", fmt::format("cannot write to standard output: {}", errno != 0 ? std::strerror(errno) : "write error"));
    return;
  }
  check_output_file(path);
  const fs::path target(path);
  const fs::path dir = parent_dir(target);
  std::error_code ec;
  const fs::path tmp = write_temp(dir, target.filename().string(), text, durable);
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ec2;
    fs::remove(tmp, ec2);
    throw invalid_input("out", fmt::format("cannot rename into '{}': {}", path, ec.message()));
  }
  if (durable) {  // the rename itself on disk
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
      (void)::fsync(dfd);
      ::close(dfd);
    }
  }
}

void check_output_directory(const std::string& dir, bool overwrite) {
  if (dir.empty()) throw invalid_input("out", "the output directory must not be empty");
  const fs::path d(dir);
  std::error_code ec;
  const fs::file_status link = fs::symlink_status(d, ec);
  const fs::file_status st = fs::status(d, ec);
  if (fs::is_symlink(link) && !fs::is_directory(st))
    throw invalid_input("out", fmt::format("'{}' is a symbolic link to {}; give a directory or a link to one", dir,
                                           fs::exists(st) ? kind_of(st) : "nothing"));
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) throw invalid_input("out", fmt::format("'{}' exists and is not a directory", dir));
    std::size_t entries = 0;
    std::string first;
    for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (entries == 0 || name < first) first = name;
      ++entries;
    }
    if (ec) throw invalid_input("out", fmt::format("cannot read directory '{}': {}", dir, ec.message()));
    if (entries > 0 && !overwrite)
      throw invalid_input("out", fmt::format("'{}' is not empty ({} {}, e.g. '{}'): the new files would mix with "
                                             "them; give a new or empty directory, or `overwrite` to replace its "
                                             "contents",
                                             dir, entries, entries == 1 ? "entry" : "entries", first));
    if (overwrite) {
      const fs::path canon = fs::canonical(d, ec);
      const fs::path cwd = fs::canonical(fs::current_path(ec), ec);
      if (!canon.empty() && !cwd.empty() && inside(cwd, canon))
        throw invalid_input("out", fmt::format("'{}' holds the current directory; `overwrite` would empty it", dir));
    }
    if (::access(d.c_str(), W_OK | X_OK) != 0) throw invalid_input("out", fmt::format("'{}' is not writable", dir));
    return;
  }
  // The nearest existing ancestor must be writable (the directory is created when the run writes).
  fs::path probe = fs::absolute(d, ec);
  while (!probe.empty() && !fs::exists(probe, ec)) probe = probe.parent_path();
  if (probe.empty() || ::access(probe.c_str(), W_OK | X_OK) != 0)
    throw invalid_input("out", fmt::format("'{}' is not writable", dir));
}

namespace {

/// Removes every entry of `dir` except `keep` (empty: none kept).
void remove_entries(const fs::path& dir, const fs::path& keep) {
  std::error_code ec;
  std::vector<fs::path> old;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (keep.empty() || it->path().filename() != keep.filename()) old.push_back(it->path());
  if (ec) throw invalid_input("out", fmt::format("cannot read directory '{}': {}", dir.string(), ec.message()));
  for (const fs::path& p : old) {
    fs::remove_all(p, ec);  // a symbolic link is removed, not followed
    if (ec) throw invalid_input("out", fmt::format("cannot remove '{}': {}", p.string(), ec.message()));
  }
}

}  // namespace

void prepare_output_directory(const std::string& dir_name, bool overwrite) {
  check_output_directory(dir_name, overwrite);
  const fs::path dir(dir_name);
  std::error_code ec;
  if (fs::is_directory(dir, ec)) {
    if (overwrite) remove_entries(dir, {});
    return;
  }
  fs::create_directories(dir, ec);
  if (ec) throw invalid_input("out", fmt::format("cannot create directory '{}': {}", dir.string(), ec.message()));
}

void write_files_atomically(const std::string& dir_name, const std::vector<std::pair<std::string, std::string>>& files,
                            bool overwrite) {
  const fs::path dir(dir_name.empty() ? std::string("out") : dir_name);
  check_output_directory(dir.string(), overwrite);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw invalid_input("out", fmt::format("cannot create directory '{}': {}", dir.string(), ec.message()));
  std::string tmpl = (dir / ".sphdrp-tmp-XXXXXX").string();
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  if (::mkdtemp(buf.data()) == nullptr)
    throw invalid_input("out",
                        fmt::format("cannot create a directory in '{}': {}", dir.string(), std::strerror(errno)));
  const fs::path tmp(buf.data());
  try {
    for (const auto& [name, text] : files) {
      const fs::path t = write_temp(tmp, name, text);
      fs::rename(t, tmp / name);
    }
    if (overwrite) remove_entries(dir, tmp);  // only now, with the new files complete beside them
    for (const auto& [name, text] : files) {
      fs::rename(tmp / name, dir / name, ec);
      if (ec)
        throw invalid_input("out", fmt::format("cannot rename into '{}': {}", (dir / name).string(), ec.message()));
    }
  } catch (...) {
    std::error_code ec2;
    fs::remove_all(tmp, ec2);
    throw;
  }
  fs::remove_all(tmp, ec);
}

AppendedFile::AppendedFile(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw invalid_input("out", fmt::format("cannot create '{}': {}", path, std::strerror(errno)));
}

AppendedFile::~AppendedFile() {
  if (fd_ >= 0) ::close(fd_);
}

AppendedFile::AppendedFile(AppendedFile&& other) noexcept : path_(std::move(other.path_)), fd_(other.fd_) {
  other.fd_ = -1;
}

AppendedFile& AppendedFile::operator=(AppendedFile&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

void AppendedFile::append(std::string_view text) {
  if (fd_ < 0) throw invalid_input("out", fmt::format("'{}' is closed", path_));
  write_all(fd_, text, path_);
}

void AppendedFile::close() {
  if (fd_ < 0) return;
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw invalid_input("out", fmt::format("cannot close '{}': {}", path_, std::strerror(errno)));
}

}  // namespace sphdrp::api
