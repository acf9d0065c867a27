#pragma once
// The one home of sphdrp's size limits: what a run may ask for before it is refused (with the
// option named, exit status 2) instead of allocating more than a machine has. The README and the
// options' --help ranges quote these values; tests/apps/hostile_test.cpp checks that each is
// refused quickly and by name.

#include <cstddef>
#include <string>

namespace sphdrp {

/// The largest q = h/dx of an SPH operator (curve, kstar, sweep, stability, plan, duct). In 3D a
/// support of kappa q dx holds about 4/3 pi (kappa q)^3 neighbours: at q = 20 the Gaussian's
/// (kappa = 3) 905,000, 98 MB and 2.8 s for a kstar; q = 100 took 2.6 GB in the battery.
inline constexpr double max_q = 20.0;
/// max_q in words, for the field tables' ranges.
inline constexpr const char* q_range = "finite, in (0, 20]";

/// The most memory a run may plan to use: min(8 GiB, physical memory).
inline constexpr double max_run_bytes_cap = 8.0 * 1024 * 1024 * 1024;

/// The most probes of a duct run (each records a row per step).
inline constexpr int max_probes = 100;

/// The largest kernel file read (shipped ones are about 10 kB; 4 MiB of numbers are refused
/// after 1.1 s and 47 MB): larger ones are refused unread.
inline constexpr std::size_t max_kernel_file_bytes = 4u << 20;
/// The largest TOML config file read.
inline constexpr std::size_t max_config_file_bytes = 1u << 20;

/// The bytes of the input file `path` given as `parameter`, read only when it is a regular file
/// of at most max_bytes (opened without blocking, so that a FIFO is refused, not waited on; read
/// to at most max_bytes + 1, so that a file growing meanwhile is refused too). Otherwise
/// invalid_input(parameter, "<prefix>not a regular file" / "<prefix>N bytes; at most ...").
[[nodiscard]] std::string read_input_file(const std::string& parameter, const std::string& path, std::size_t max_bytes,
                                          const std::string& prefix);

/// The range of physical scales (the planner's fmax in Hz, c0 in m/s, distance, length, width,
/// depth in m, time_span in s; the duct's rho0 and c0): wide enough for any acoustics, narrow
/// enough that their products and quotients stay finite.
inline constexpr double min_physical_scale = 1e-12;
inline constexpr double max_physical_scale = 1e12;

/// Throws invalid_input(parameter, ...) unless q is finite, > 0 and <= max_q.
void require_q(const std::string& parameter, double q);

/// min(max_run_bytes_cap, the machine's physical memory).
[[nodiscard]] double max_run_bytes();

/// Throws invalid_input(parameter, "<what> needs about X GB; at most Y GB (...)") when `bytes`
/// exceeds max_run_bytes(); `what` names the run, `hint` says which options reduce it.
void require_fits(const std::string& parameter, double bytes, const std::string& what, const std::string& hint);

}  // namespace sphdrp
