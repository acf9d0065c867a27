#pragma once
// Temporary directories, whole-file reads and runs of a command for the tests that run the
// command line.

#include <stdlib.h>  // mkdtemp
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace sphdrp::test {

/// A fresh temporary directory, removed with its contents at scope exit.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& prefix = "sphdrp_test") {
    std::string t = (std::filesystem::temp_directory_path() / (prefix + "_XXXXXX")).string();
    std::vector<char> buf(t.begin(), t.end());
    buf.push_back('\0');
    if (::mkdtemp(buf.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + t);
    path = buf.data();
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

/// The whole file as a string (empty when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// What a command run through the shell left: its exit status (-1 when it did not exit, e.g.
/// killed by a signal), its standard output (when captured) and its standard error.
struct CliRun {
  int status = -1;
  std::string out;
  std::string err;
};

/// Runs `command` through the shell with standard error captured, and standard output too
/// unless capture_stdout is false (then the command's own redirections apply).
inline CliRun run_shell(const std::string& command, bool capture_stdout = true) {
  TempDir dir("sphdrp_run");
  const std::filesystem::path out = dir.path / "stdout", err = dir.path / "stderr";
  std::string cmd = command;
  if (capture_stdout) cmd += " > '" + out.string() + "'";
  cmd += " 2> '" + err.string() + "'";
  const int rc = std::system(cmd.c_str());
  CliRun r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  if (capture_stdout) r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

#ifdef SPHDRP_CLI
/// Runs `sphdrp <args>` (args already shell-quoted where needed).
inline CliRun run_cli(const std::string& args, bool capture_stdout = true) {
  return run_shell("'" + std::string(SPHDRP_CLI) + "' " + args, capture_stdout);
}
#endif

}  // namespace sphdrp::test
