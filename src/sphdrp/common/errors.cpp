#include "sphdrp/common/errors.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <utility>

#include "sphdrp/common/limits.hpp"

namespace sphdrp {

namespace {

std::string what_text(const std::string& parameter, const std::string& detail) {
  const std::string d = spell_references(detail, Spelling::neutral);
  return parameter.empty() ? d : parameter + ": " + d;
}

}  // namespace

std::string spell_parameter(std::string_view parameter, Spelling spelling) {
  std::string name(parameter);
  switch (spelling) {
    case Spelling::neutral:
    case Spelling::python:
      return name;  // Python: the keyword argument's own name
    case Spelling::cli:
    case Spelling::toml: {
      for (char& c : name)
        if (c == '_') c = '-';
      return spelling == Spelling::cli ? "--" + name : name;
    }
  }
  return name;
}

std::string spell_references(std::string_view text, Spelling spelling) {
  std::string out;
  out.reserve(text.size() + 8);
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t open = text.find('`', i);
    if (open == std::string_view::npos) break;
    const std::size_t close = text.find('`', open + 1);
    if (close == std::string_view::npos) break;
    out.append(text.substr(i, open - i));
    out += spell_parameter(text.substr(open + 1, close - open - 1), spelling);
    i = close + 1;
  }
  out.append(text.substr(i));
  return out;
}

invalid_input::invalid_input(std::string parameter, std::string detail)
    : std::invalid_argument(what_text(parameter, detail)),
      parameter_(std::move(parameter)),
      detail_(std::move(detail)) {}

std::string invalid_input::render(Spelling spelling) const {
  const std::string d = spell_references(detail_, spelling);
  return parameter_.empty() ? d : spell_parameter(parameter_, spelling) + ": " + d;
}

std::string message_of(const std::exception& e, Spelling spelling) {
  if (const auto* bad = dynamic_cast<const invalid_input*>(&e)) return bad->render(spelling);
  return spell_references(e.what(), spelling);
}

void require_finite_positive(const std::string& parameter, double value) {
  if (!std::isfinite(value) || !(value > 0.0))
    throw invalid_input(parameter, fmt::format("{} must be finite and > 0", value));
}

void require_q(const std::string& parameter, double q) {
  if (!std::isfinite(q) || !(q > 0.0) || q > max_q)
    throw invalid_input(parameter,
                        fmt::format("{} must be finite and in (0, {}] (the largest q: a 3D support of q = {} "
                                    "already holds about a million neighbours)",
                                    q, max_q, max_q));
}

std::string read_input_file(const std::string& parameter, const std::string& path, std::size_t max_bytes,
                            const std::string& prefix) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw invalid_input(parameter, fmt::format("{}cannot be opened for reading", prefix));
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))
    throw invalid_input(parameter, fmt::format("{}not a regular file", prefix));
  auto too_large = [&](unsigned long long bytes) {
    return invalid_input(parameter, fmt::format("{}{} bytes; at most {} MiB are read", prefix, bytes, max_bytes >> 20));
  };
  if (static_cast<unsigned long long>(st.st_size) > max_bytes)
    throw too_large(static_cast<unsigned long long>(st.st_size));
  std::string text(static_cast<std::size_t>(st.st_size) + 1, '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw invalid_input(parameter, fmt::format("{}cannot be read: {}", prefix, std::strerror(errno)));
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
    if (got == text.size()) {  // it grew since fstat: read on, to the limit
      if (text.size() > max_bytes) throw too_large(text.size());
      text.resize(std::min(max_bytes + 1, 2 * text.size()));
    }
  }
  text.resize(got);
  return text;
}

double max_run_bytes() {
  double physical = max_run_bytes_cap;
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0) physical = static_cast<double>(pages) * static_cast<double>(page);
  return std::min(max_run_bytes_cap, physical);
}

void require_fits(const std::string& parameter, double bytes, const std::string& what, const std::string& hint) {
  const double limit = max_run_bytes();
  if (!(bytes <= limit))
    throw invalid_input(parameter, fmt::format("{} needs about {:.3g} GB of memory; at most {:.3g} GB (min(8 GiB, "
                                               "physical memory)): {}",
                                               what, bytes / 1e9, limit / 1e9, hint));
}

}  // namespace sphdrp
