#pragma once
/// @file lattice_fill.h
/// Places a charge of mixed sizes in a region before it settles under gravity.

#include <functional>
#include <string>
#include <vector>

#include "tumbler/charge/vec3.h"

namespace tumbler::charge {

/// One size class of the charge, given by its share of the charge's mass.
struct SizeClass {
  double diameter;       ///< [m]
  double mass_fraction;  ///< share of the total charge mass [-]
  double density;        ///< [kg/m^3]
  int material;          ///< material index
};

struct FillRequest {
  std::vector<SizeClass> classes;
  double total_mass = 0;  ///< [kg]
  Vec3 box_min{0, 0, 0},
      box_max{0, 0, 0};  ///< region of the lattice sites (z: [0, L) when periodic)
  /// True when a sphere of the given radius at the given centre is clear of every wall.
  std::function<bool(const Vec3& centre, double radius)> fits;
  unsigned seed = 1;
  double gap_factor = 1.02;  ///< lattice spacing over diameter
};

struct FillResult {
  std::vector<Vec3> position;
  std::vector<real> radius, density;
  std::vector<int> material;
  std::vector<long long> count_per_class;
  double mass = 0;  ///< placed mass [kg]
};

/// Counts of each class that make up `total_mass`: n_k = round(f_k M / m_k).
std::vector<long long> class_counts(const std::vector<SizeClass>& classes, double total_mass);

/// Fills a cubic lattice of sites (spacing = largest diameter x gap_factor), lowest sites
/// first. A site holds one ball of the largest class or a sub-lattice of smaller ones
/// (as many as fit with the same gap); classes are spread over the sites at random, so
/// the charge starts mixed, and each ball sits at a random point of its slack, so that no
/// two layers of the lattice stay in exact planes. Throws std::invalid_argument, saying how much room was
/// missing, when the region cannot hold the charge.
FillResult lattice_fill(const FillRequest& request);

}  // namespace tumbler::charge
