// VTU frames of the liner (deal.II DataOut) and the .pvd collection that lists them.

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_component_interpretation.h>
#include <deal.II/numerics/data_out.h>

#include <filesystem>
#include <fstream>

#include "liner_model_impl.h"

namespace tumbler::structure {

using namespace dealii;

std::string LinerModel::write_vtu(const std::string& directory,
                                  const std::string& basename,
                                  unsigned frame) const {
  const Impl& m = *impl_;
  std::filesystem::create_directories(directory);
  const std::size_t n_cells = m.triangulation.n_active_cells();
  Vector<float> von_mises(n_cells), pressure(n_cells), energy(n_cells), material(n_cells),
      rank(n_cells);
  Vector<float> max_von_mises(n_cells), max_abs_pressure(n_cells);
  m.u.update_ghost_values();
  m.v.update_ghost_values();
  m.for_each_cell_stress(m.u, [&](std::size_t c, const detail::CellStress& cs) {
    const auto k = m.cell_active_index[c];
    von_mises[k] = static_cast<float>(cs.von_mises);
    pressure[k] = static_cast<float>(cs.pressure);
    energy[k] = static_cast<float>(cs.energy_density);
  });
  const float this_rank = static_cast<float>(Utilities::MPI::this_mpi_process(m.comm));
  for (std::size_t c = 0; c < m.cell_material.size(); ++c) {
    const auto k = m.cell_active_index[c];
    material[k] = static_cast<float>(m.cell_material[c] + 1);  // the mesh's material id
    rank[k] = this_rank;
    max_von_mises[k] = static_cast<float>(m.cell_max_von_mises[c]);
    max_abs_pressure[k] = static_cast<float>(m.cell_max_abs_pressure[c]);
  }
  DataOut<3> out;
  out.attach_dof_handler(m.dof_handler);
  const std::vector<DataComponentInterpretation::DataComponentInterpretation> vector3(
      3, DataComponentInterpretation::component_is_part_of_vector);
  out.add_data_vector(m.u, std::vector<std::string>(3, "displacement"), DataOut<3>::type_dof_data,
                      vector3);
  out.add_data_vector(m.v, std::vector<std::string>(3, "velocity"), DataOut<3>::type_dof_data,
                      vector3);
  out.add_data_vector(von_mises, "von_mises", DataOut<3>::type_cell_data);
  out.add_data_vector(pressure, "pressure", DataOut<3>::type_cell_data);
  out.add_data_vector(energy, "strain_energy_density", DataOut<3>::type_cell_data);
  out.add_data_vector(max_von_mises, "max_von_mises", DataOut<3>::type_cell_data);
  out.add_data_vector(max_abs_pressure, "max_abs_pressure", DataOut<3>::type_cell_data);
  out.add_data_vector(material, "material", DataOut<3>::type_cell_data);
  out.add_data_vector(rank, "rank", DataOut<3>::type_cell_data);
  out.build_patches(m.mapping);
  return out.write_vtu_with_pvtu_record(directory + "/", basename, frame, m.comm, 4, 0);
}

void write_pvd(const std::string& path,
               const std::vector<std::pair<double, std::string>>& frames,
               MPI_Comm communicator) {
  if (Utilities::MPI::this_mpi_process(communicator) != 0)
    return;
  const std::string partial = path + ".partial";
  {
    std::ofstream file(partial);
    if (!file)
      throw std::runtime_error("cannot write " + partial);
    DataOutBase::write_pvd_record(file, frames);
  }
  std::filesystem::rename(partial, path);
}

}  // namespace tumbler::structure
