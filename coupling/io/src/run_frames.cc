#include "tumbler/coupling/io/run_frames.h"

#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tumbler/coupling/exchange/liner_output_model.h"
#include "tumbler/coupling/io/vtk_output.h"
#include "tumbler/structure/liner_model.h"

namespace tumbler::coupling::io {
namespace {

namespace fs = std::filesystem;

std::vector<std::array<int, 3>> triangle_list(const meshes::SurfaceMesh& s) {
  std::vector<std::array<int, 3>> tris;
  for (const auto& t : s.triangles)
    tris.push_back({int(t[0]), int(t[1]), int(t[2])});
  return tris;
}

/// The frames as VTK XML files and .pvd collections, the deformable liner's volume from the
/// deal.II model that mirrors the explicit liner.
class VtkFrames final : public RunFrames {
 public:
  explicit VtkFrames(std::string directory) : directory_(std::move(directory)) {}
  void write_particles(double time, const charge::ParticleSnapshot& particles) override;
  void write_slurry(double time, const charge::SphSnapshot& slurry, double spacing) override;
  void write_rigid_liner(double time, const meshes::SurfaceMesh& walls, double a) override;
  void write_deformable_liner(double time,
                              const exchange::LinerCoupler& coupler,
                              const meshes::SurfaceMesh& wall,
                              const analysis::WearTotals& wear) override;
  void write_collections() const override;
  Written written() const override {
    return {particle_frames_, liner_frames_, surface_frames_, slurry_frames_};
  }
  void set_written(const Written& w) override {
    particle_frames_ = w.particles;
    liner_frames_ = w.liner;
    surface_frames_ = w.surface;
    slurry_frames_ = w.slurry;
  }

 private:
  std::string directory_;
  std::unique_ptr<exchange::LinerOutputModel> liner_model_;
  std::vector<std::pair<double, std::string>> particle_frames_, liner_frames_, surface_frames_,
      slurry_frames_;
};

void VtkFrames::write_particles(double time, const charge::ParticleSnapshot& p) {
  ParticleFrame f;
  for (std::size_t k = 0; k < p.position.size(); ++k) {
    f.position.push_back({p.position[k].x, p.position[k].y, p.position[k].z});
    f.velocity.push_back({p.velocity_now[k].x, p.velocity_now[k].y, p.velocity_now[k].z});
    f.radius.push_back(p.radius[k]);
    f.material.push_back(p.material[k]);
    f.id.push_back(int(k));
  }
  const std::string name = fmt::format("particles_{:05d}.vtp", particle_frames_.size());
  write_particles_vtp((fs::path(directory_) / name).string(), f);
  particle_frames_.emplace_back(time, name);
}

void VtkFrames::write_slurry(double time, const charge::SphSnapshot& p, double spacing) {
  ParticleFrame f;
  std::vector<double> pressure, density;
  for (std::size_t k = 0; k < p.position.size(); ++k) {
    f.position.push_back({p.position[k].x, p.position[k].y, p.position[k].z});
    f.velocity.push_back({p.velocity[k].x, p.velocity[k].y, p.velocity[k].z});
    f.radius.push_back(0.5 * spacing);
    pressure.push_back(p.pressure[k]);
    density.push_back(p.density[k]);
  }
  f.scalars = {{"pressure", pressure}, {"density", density}};
  const std::string name = fmt::format("slurry_{:05d}.vtp", slurry_frames_.size());
  write_particles_vtp((fs::path(directory_) / name).string(), f);
  slurry_frames_.emplace_back(time, name);
}

void VtkFrames::write_rigid_liner(double time, const meshes::SurfaceMesh& walls, double a) {
  std::vector<std::array<double, 3>> verts;
  for (const auto& v : walls.vertices)
    verts.push_back(
        {std::cos(a) * v[0] - std::sin(a) * v[1], std::sin(a) * v[0] + std::cos(a) * v[1], v[2]});
  const std::string name = fmt::format("liner_{:05d}.vtp", liner_frames_.size());
  std::vector<double> tag(walls.triangle_tag.begin(), walls.triangle_tag.end());
  write_surface_vtp((fs::path(directory_) / name).string(), verts, triangle_list(walls),
                    {{"segment", tag}});
  liner_frames_.emplace_back(time, name);
}

void VtkFrames::write_deformable_liner(double time,
                                       const exchange::LinerCoupler& coupler,
                                       const meshes::SurfaceMesh& wall,
                                       const analysis::WearTotals& wear) {
  if (!liner_model_)
    liner_model_ = std::make_unique<exchange::LinerOutputModel>(coupler);
  liner_model_->sync();
  const structure::LinerModel& model = liner_model_->model();
  const unsigned index = unsigned(liner_frames_.size());
  const fs::path frames = fs::path(directory_) / "liner_frames";
  fs::create_directories(frames);
  const std::string volume = "liner_frames/" + model.write_vtu(frames.string(), "liner", index);
  const std::vector<double> x = model.surface_positions();
  std::vector<std::array<double, 3>> verts(wall.vertex_count());
  for (std::size_t i = 0; i < verts.size(); ++i)
    verts[i] = {x[3 * i], x[3 * i + 1], x[3 * i + 2]};
  const std::vector<std::array<int, 3>> tris = triangle_list(wall);
  // Triangle fields: the displacement of the centroid and the wear so far.
  const std::size_t nt = tris.size();
  const charge::WallWear& w = wear.totals();
  const analysis::SurfaceTriangleMap& map = wear.triangles();
  std::vector<double> disp(nt), wear_n(nt), wear_s(nt), excess(nt), archard(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    double u2 = 0;
    for (int k = 0; k < 3; ++k) {
      double s = 0;
      for (int v = 0; v < 3; ++v)
        s += (verts[tris[t][v]][k] - wall.vertices[tris[t][v]][k]) / 3.0;
      u2 += s * s;
    }
    disp[t] = std::sqrt(u2);
    const double a = map.area[t];
    wear_n[t] = w.normal_dissipation[t] / a;
    wear_s[t] = w.shear_dissipation[t] / a;
    excess[t] = w.impact_excess_energy[t] / a;
    archard[t] = wear.archard_volume(t) / a;
  }
  std::vector<double> part(map.part.begin(), map.part.end());
  const std::string surface = fmt::format("liner_frames/liner_surface_{:05d}.vtp", index);
  write_surface_vtp((fs::path(directory_) / surface).string(), verts, tris,
                    {{"displacement_magnitude", disp},
                     {"normal_dissipation_per_area", wear_n},
                     {"shear_dissipation_per_area", wear_s},
                     {"impact_excess_energy_per_area", excess},
                     {"archard_depth", archard},
                     {"part", part}});
  liner_frames_.emplace_back(time, volume);
  surface_frames_.emplace_back(time, surface);
}

void VtkFrames::write_collections() const {
  if (particle_frames_.empty())
    return;
  write_pvd((fs::path(directory_) / "particles.pvd").string(), particle_frames_);
  write_pvd((fs::path(directory_) / "liner.pvd").string(), liner_frames_);
  if (!surface_frames_.empty())
    write_pvd((fs::path(directory_) / "liner_surface.pvd").string(), surface_frames_);
  if (!slurry_frames_.empty())
    write_pvd((fs::path(directory_) / "slurry.pvd").string(), slurry_frames_);
}

}  // namespace

bool frames_available() {
  return true;
}

std::unique_ptr<RunFrames> open_frames(const std::string& directory) {
  return std::make_unique<VtkFrames>(directory);
}

}  // namespace tumbler::coupling::io
