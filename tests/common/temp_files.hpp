#pragma once
// Temporary directories, whole-file reads and runs of a command for the tests that run the
// command line.

#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>  // mkdtemp
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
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

/// Names in `dir` that look like temporaries: dot-files or *.tmp*.
inline std::vector<std::string> temporaries_in(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.front() == '.' || name.find(".tmp") != std::string::npos) out.push_back(name);
  }
  return out;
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

/// Starts `argv` (argv[0] a path; no shell) with its standard error into `err`, and SIGINT and
/// SIGTERM at their default actions (a test run from a background shell may inherit them
/// ignored). Returns the child's pid.
inline pid_t spawn_process(const std::vector<std::string>& argv_strings, const std::filesystem::path& err) {
  std::vector<std::string> argv_s = argv_strings;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) ::dup2(fd, 2);
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Waits up to `seconds` for the child; kills it (SIGKILL) and returns -1 when it does not end.
/// Otherwise its wait status.
inline int wait_for_process(pid_t pid, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (std::chrono::steady_clock::now() < until) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return status;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}

#ifdef SPHDRP_CLI
/// Starts `sphdrp duct <args>` with spawn_process.
inline pid_t spawn_duct(const std::vector<std::string>& args, const std::filesystem::path& err) {
  std::vector<std::string> argv = {SPHDRP_CLI, "duct"};
  argv.insert(argv.end(), args.begin(), args.end());
  return spawn_process(argv, err);
}

/// Runs `sphdrp <args>` (args already shell-quoted where needed).
inline CliRun run_cli(const std::string& args, bool capture_stdout = true) {
  // Appended piece by piece: `"'" + std::string(...)` trips GCC 12's -Wstringop-overflow false
  // positive at -O3.
  std::string command = "'";
  command += SPHDRP_CLI;
  command += "' ";
  command += args;
  return run_shell(command, capture_stdout);
}
#endif

}  // namespace sphdrp::test
