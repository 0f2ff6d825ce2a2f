// Tumbler - VTK XML output for ParaView: particle frames, surface meshes and
// the .pvd collection tying frames to simulation times.
//
// Every file is written as `path + ".partial"` and renamed to `path` once
// complete, so an interrupted run never leaves a truncated frame under the
// final name. .vtp files are binary appended (raw, not base64), zlib
// compressed, with 64-bit headers. All functions throw std::runtime_error on
// bad input or when a file cannot be written (naming the file).
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace tumbler::coupling::io {

/// One particle snapshot. `position` is required; every other member is
/// either empty (the array is left out of the file) or has one entry per
/// particle.
struct ParticleFrame {
  std::vector<std::array<double, 3>> position;  // [m]
  std::vector<std::array<double, 3>> velocity;  // [m/s]
  std::vector<double> radius;                   // [m]
  std::vector<int> material;
  std::vector<int> id;
  /// Further point scalars by name (the slurry's pressure and density).
  std::vector<std::pair<std::string, std::vector<double>>> scalars;
};

/// Points (each also a vertex cell, so every ParaView representation shows
/// them) with point data "velocity" (3 components), "radius", "diameter"
/// (= 2 radius, for the Point Gaussian representation's scale array),
/// "material" and "id" (int32), and the further scalars by their names, each where present in
/// `frame`.
void write_particles_vtp(const std::string& path, const ParticleFrame& frame);

/// Triangle surface (triangles as polys, 0-based vertex indices) with one
/// float64 cell-data array per entry of `cell_scalars` (name, one value per
/// triangle).
void write_surface_vtp(
    const std::string& path,
    const std::vector<std::array<double, 3>>& vertices,
    const std::vector<std::array<int, 3>>& triangles,
    const std::vector<std::pair<std::string, std::vector<double>>>& cell_scalars);

/// ParaView collection: writes `path` with one
/// <DataSet timestep=".." part=".." file=".."/> per entry (time, file), in the
/// given order. Relative file names are written as given and are read by
/// ParaView relative to the .pvd's folder; absolute ones are made relative to
/// that folder. Entries sharing a timestep get part 0, 1, 2, ... (ParaView
/// shows them as blocks of one multiblock dataset).
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& frames);

}  // namespace tumbler::coupling::io
