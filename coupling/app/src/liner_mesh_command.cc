#include <deal.II/base/mpi.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "tumbler/coupling/app/liner_commands.h"
#include "tumbler/coupling/case/liner_mesh.h"
#include "tumbler/meshes/hex_mesh_quality.h"
#include "tumbler/meshes/hex_mesh_vtu.h"

namespace tumbler::coupling::app {

using cases::Case;

std::string run_mesh_command(const Case& c, bool print) {
  const meshes::HexMesh mesh = build_liner_mesh(c);
  const meshes::HexMeshQuality q = meshes::measure_quality(mesh);
  const std::string dir = c.run.output_directory;
  const std::string volume = dir + "/liner_mesh.vtu", surface = dir + "/liner_surface.vtu";
  // Under mpirun every rank builds the mesh; one writes it.
  const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  print = print && root;
  if (root) {
    std::filesystem::create_directories(dir);
    meshes::write_hex_mesh_vtu(mesh, volume);
    meshes::write_boundary_vtu(mesh, surface);
  }
  std::ostringstream out;
  out << "liner mesh ("
      << (c.structure.gmsh_file.empty() ? "from the Liner profile" : c.structure.gmsh_file)
      << "):\n"
      << "  hexahedra      " << q.cells << "  (lifter " << q.cells_by_material[0] << ", plate "
      << q.cells_by_material[1] << ", steel " << q.cells_by_material[2] << ")\n"
      << "  vertices       " << q.vertices << "  (" << 3 * q.vertices
      << " DoFs with trilinear elements)\n"
      << "  boundary faces " << q.boundary_faces << "  (bolted face " << q.faces_by_boundary[0]
      << ", contact surface " << q.faces_by_boundary[1] << ", axial front "
      << q.faces_by_boundary[2] << ", axial back " << q.faces_by_boundary[3] << ")\n"
      << "  volume         " << q.volume << " m^3\n"
      << "  edges          " << q.min_edge * 1e3 << " to " << q.max_edge * 1e3 << " mm\n"
      << "  quality        minimum Jacobian " << q.min_jacobian << " m^3, minimum scaled Jacobian "
      << q.min_scaled_jacobian << ", largest aspect ratio " << q.max_aspect_ratio << "\n"
      << "  wrote " << volume << " and " << surface << "\n";
  if (print)
    std::fputs(out.str().c_str(), stdout);
  return out.str();
}

}  // namespace tumbler::coupling::app
