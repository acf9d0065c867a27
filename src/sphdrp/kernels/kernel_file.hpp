#pragma once
// Kernels loaded from a self-describing JSON file (written by `sphdrp design`).
// The file format and its checks are documented in data/kernels/README.md.

#include <filesystem>

#include "sphdrp/kernels/kernel.hpp"

namespace sphdrp {

/// Loads and validates a kernel file. Throws std::runtime_error with one line naming the file,
/// the field and what is wrong.
[[nodiscard]] Kernel load_kernel_file(const std::filesystem::path& path);

} // namespace sphdrp
