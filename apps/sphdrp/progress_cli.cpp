#include "progress_cli.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace sphdrp::cli {

namespace {

// The command line's own state (one process, one run): whether a \r line is showing and how
// wide it was (a shorter line is padded to cover it).
bool line_open = false;
std::size_t line_width = 0;

}  // namespace

ProgressThrottle with_environment(ProgressThrottle t) {
  const char* v = std::getenv(progress_seconds_variable);
  if (v == nullptr) return t;
  const std::string text(v);
  double s = std::nan("");
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), s);
  if (text.empty() || ec != std::errc{} || end != text.data() + text.size() || !(s >= 0.0 && s <= 86400.0)) {
    std::string shown;  // one line, whatever the variable holds
    for (const char ch : text.substr(0, 40)) shown += std::isprint(static_cast<unsigned char>(ch)) ? ch : '?';
    throw std::invalid_argument(
        fmt::format("{}: '{}' must be a number of seconds in [0, 86400] (the first progress line after it, "
                    "further lines at least that far apart)",
                    progress_seconds_variable, shown));
  }
  t.first_after_s = s;
  t.min_interval_s = s;
  return t;
}

ProgressCallback stderr_progress() {
  const bool tty = ::isatty(fileno(stderr)) != 0;
  if (!tty)
    return throttled(with_environment(plain_lines_throttle()),
                     [](const ProgressTick& t) { std::fputs((format_progress(t) + "\n").c_str(), stderr); });
  return throttled(with_environment(terminal_throttle()), [](const ProgressTick& t) {
    std::string line = format_progress(t);
    const std::size_t width = line.size();
    if (width < line_width) line.append(line_width - width, ' ');
    line_width = width;
    const bool last = t.done >= t.total;
    std::fputs(("\r" + line + (last ? "\n" : "")).c_str(), stderr);
    std::fflush(stderr);
    line_open = !last;
    if (last) line_width = 0;
  });
}

void end_progress_line() {
  if (!line_open) return;
  std::fputs("\n", stderr);
  line_open = false;
  line_width = 0;
}

}  // namespace sphdrp::cli
