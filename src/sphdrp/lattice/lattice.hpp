#pragma once
// Uniform particle lattices of spacing dx = 1 (all lengths in units of dx).
// Particle volume V = m_j / rho_j: 1 (line), 1 (square), sqrt(3)/2 (hexagonal), 1 (cubic).

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace sphdrp {

enum class LatticeKind { line, square, hex, cubic };

/// Every lattice kind, in the order of the enumeration.
inline constexpr std::array<LatticeKind, 4> all_lattice_kinds{LatticeKind::line, LatticeKind::square, LatticeKind::hex,
                                                              LatticeKind::cubic};

/// A neighbour of the particle at the origin: offset x_j - x_i (units of dx) and its length.
struct Offset {
  std::array<double, 3> x{};
  double r = 0.0;
};

class Lattice {
 public:
  explicit Lattice(LatticeKind kind);

  [[nodiscard]] LatticeKind kind() const { return kind_; }
  [[nodiscard]] std::string name() const;
  [[nodiscard]] int dim() const { return dim_; }
  /// Particle volume m_j/rho_j in units of dx^d.
  [[nodiscard]] double particle_volume() const { return volume_; }
  /// Every lattice point with 0 < |x| < radius, sorted by (r, x) so sums are deterministic.
  /// Throws sphdrp::invalid_input ("radius: ...") for radius <= 0 or not finite.
  [[nodiscard]] std::vector<Offset> neighbours(double radius) const;
  /// Angle of the smallest direction sector that generates all others by the lattice's
  /// symmetry (degrees): 0 for the line, 45 for square and cubic, 30 for hexagonal.
  [[nodiscard]] double symmetry_sector_deg() const;
  /// The reciprocal basis b_i with a_i . b_j = 2 pi delta_ij, one vector per dimension (units
  /// of 1/dx): 2 pi times the axes for line, square and cubic; for the hexagonal lattice, with
  /// a1 = (1, 0) and a2 = (1/2, sqrt(3)/2), b1 = 2 pi (1, -1/sqrt(3)) and b2 = 2 pi (0, 2/sqrt(3)).
  /// The symbol Ghat(k) of every operator on the lattice is periodic over it.
  [[nodiscard]] std::vector<std::array<double, 3>> reciprocal_basis() const;

 private:
  LatticeKind kind_;
  int dim_;
  double volume_;
};

/// Parses "line", "square", "hex", "cubic". Throws sphdrp::invalid_input on "lattice".
[[nodiscard]] LatticeKind parse_lattice(std::string_view name);
/// The default lattice of a dimension: line, square, cubic.
[[nodiscard]] LatticeKind default_lattice(int dim);

}  // namespace sphdrp
