// Experiment, not a test (nothing is asserted; it prints what happens): does a 10 mm ball resting
// on a rubber lifter's top go through the liner's surface when a 30 mm ball falls on it?
// It looks for the way a small ball could leave the coupled pilot slice through the liner
// (docs/validation.md, where the coupled run stands). The rubber, mesh and contact are the pilot's
// (mu = 1.5 MPa Blatz-Ko, 15 mm elements, E = 1e8 Pa contact, 15% added mass, alpha = 100 1/s) on a
// small mill (D = 0.6 m, 0.1 m slice, lifter 0 at the bottom, no gravity, not turning).
//   small_ball_under_impact [SPEED m/s = 7] [ELEMENT SIZE m = 0.015] [MILL RADIUS m = 0.3]
//                           [X OFFSET m = 0]
// X OFFSET moves both balls along the lifter's top (its half width is 0.025 m). It prints both
// balls every 100 exchanges and the deepest the small ball's centre went past the undeformed top.
// Built on request: cmake --build build --target small_ball_under_impact.
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "tumbler/charge/charge_solver.h"
#include "tumbler/coupling/app/mill_run.h"
#include "tumbler/coupling/case/case_parameters.h"
#include "tumbler/coupling/exchange/liner_coupler.h"
#include "tumbler/structure/liner_model.h"
using namespace tumbler;
using charge::Vec3;
int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  const double v = argc > 1 ? std::atof(argv[1]) : 7.0;
  const double esize = argc > 2 ? std::atof(argv[2]) : 0.015;
  const std::string body = R"(subsection Mill
  set Diameter = 0.6
  set Length = 0.1
  set Fraction of critical speed = 0
  set Settling time = 0.2
  set Spin-up time = 0
  set Revolutions = 0
end
subsection Liner
  set Plate thickness = 0.04
  set Lifter count = 6
  set Lifter height = 0.1
  set Lifter base width = 0.1
  set Lifter top width = 0.05
  set First lifter angle = 90
  set Young's modulus = 1e8
end
subsection Liner mesh
  set Profile element size = )" +
                           std::to_string(esize) + R"(
  set Thickness element size = )" +
                           std::to_string(esize) + R"(
  set Axial element size = 0.0125
end
subsection Charge
  set Size classes = 0.010:0.5:steel, 0.030:0.5:steel
  set Filling = 0.05
  set Contact law = hertz-mindlin
  subsection Steel
    set Young's modulus = 1e8
  end
end
subsection Coupling
  set Liner = deformable
  set Added mass limit = 0.15
end
subsection Structure
  set Rayleigh alpha = 100
end
subsection Rubber
  set Model = blatz-ko
  set Shear modulus = 1.5e6
  set Poisson's ratio = 0.463
  set Blatz-Ko f = 1
end
subsection Output
  set Directory = small_ball_out
  set Plots = false
  set Frame interval = 0
end
)";
  // The case is written to the current folder; an existing small_ball_case.prm is used as it is,
  // so its rubber, mesh or contact can be changed without a rebuild.
  if (!std::filesystem::exists("small_ball_case.prm"))
    std::ofstream("small_ball_case.prm") << body;
  const coupling::cases::Case c = coupling::cases::read_case("small_ball_case.prm");
  auto coupler = std::make_unique<coupling::exchange::LinerCoupler>(c);
  const meshes::SurfaceMesh wall = coupler->charge_wall();
  coupling::cases::MillModel m = coupling::cases::build_mill_model(c.mill, &wall);
  m.setup.record_vertex_impulse = true;
  coupler->apply(coupler->plan_exchange(m), m);
  const double R_top = (argc > 3 ? std::atof(argv[3]) : 0.3) - 0.1, rs = 0.005, rl = 0.015;
  const double x0 = argc > 4 ? std::atof(argv[4]) : 0.0;
  auto& s = m.setup;
  s.position = {Vec3{x0, -(R_top - rs + 0.0002), 0.05},
                Vec3{x0, -(R_top - 2 * rs - rl - 0.0005), 0.05}};
  s.velocity = {Vec3{0, 0, 0}, Vec3{0, -v, 0}};
  s.spin = {Vec3{0, 0, 0}, Vec3{0, 0, 0}};
  s.radius = {charge::real(rs), charge::real(rl)};
  s.density = {7800, 7800};
  s.material = {0, 0};
  s.gravity = Vec3{0, 0, 0};
  auto solver = charge::make_charge_solver(s, charge::Backend::cpu);
  std::printf("dt %.3e n %d added %.3g kg k %.3g c %.3g\n", s.time_step,
              coupler->plan().charge_steps_per_exchange, coupler->added_mass(),
              coupler->plan().contact_stiffness, coupler->plan().contact_damping);
  double deepest = 0;
  for (int e = 0; e < 6000; ++e) {
    coupler->exchange(*solver, 0, 0);
    const auto p = solver->snapshot();
    const double depth =
        -p.position[0].y - R_top;  // the small ball's centre past the plane of the undeformed top
    deepest = std::max(deepest, depth);
    if (e % 100 == 0)
      std::printf("e %d t %.5f small y %.5f vy %.3f  large y %.5f vy %.3f\n", e, solver->time(),
                  p.position[0].y, p.velocity[0].y, p.position[1].y, p.velocity[1].y);
  }
  const auto p = solver->snapshot();
  std::printf(
      "deepest small-ball centre beyond the undeformed top: %.4f m (radius %.3f); final small y "
      "%.4f vy %.3f\n",
      deepest, rs, p.position[0].y, p.velocity[0].y);
  MPI_Finalize();
}
