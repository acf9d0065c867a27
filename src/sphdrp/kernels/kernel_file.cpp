#include "sphdrp/kernels/kernel_file.hpp"

#include <stdexcept>

namespace sphdrp {

Kernel load_kernel_file(const std::filesystem::path& path) {
  throw std::runtime_error(path.string() + ": kernel files are not supported yet");
}

} // namespace sphdrp
