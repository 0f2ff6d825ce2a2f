// The two-way charge-liner coupling: momentum across the interface every exchange, a ball on a
// deformable lifter, a charge at rest on the rubber (reaction = weight, dynamics = statics), on
// the steel ring, and with its voids filled by the pulp, and the coupled run's bad input.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "coupled_system.h"
#include "small_mill_case.h"
#include "tumbler/coupling/analysis/shell_sensors.h"
#include "tumbler/coupling/app/liner_commands.h"
#include "tumbler/coupling/app/mill_run.h"
#include "tumbler/coupling/case/case_parameters.h"
#include "tumbler/coupling/case/liner_mesh.h"
#include "tumbler/coupling/exchange/liner_coupler.h"
#include "tumbler/coupling/exchange/liner_output_model.h"
#include "tumbler/coupling/exchange/slurry_coupler.h"
#include "tumbler/meshes/gmsh_io.h"
#include "tumbler/structure/explicit/explicit_liner.h"
#include "tumbler/structure/liner_model.h"

namespace tumbler::coupling {
namespace {

using namespace cases;
using namespace analysis;
using namespace exchange;
using namespace app;
using namespace test;

namespace fs = std::filesystem;
using charge::Vec3;

/// One ball of radius r just above the top of the bottom lifter (lifter 0), falling at speed v.
void one_ball_above_bottom_lifter(charge::ChargeSetup& s, double R_top, double r, double v) {
  s.position = {Vec3{0, charge::real(-(R_top - r - 0.002)), charge::real(0.03)}};
  s.velocity = {Vec3{0, charge::real(-v), 0}};
  s.spin = {Vec3{0, 0, 0}};
  s.radius = {charge::real(r)};
  s.density = {7800};
  s.material = {0};
  s.gravity = Vec3{0, 0, 0};
}

double tolerance_for(double scale) {
  return 200 * std::numeric_limits<charge::real>::epsilon() * scale;
}

struct DropResult {
  double rebound_speed = 0, peak_force = 0;
  int contact_exchanges = 0;
};

TEST(CoupledExchange, BallOnADeformableLifterConservesMomentumEveryExchange) {
  const TestWorkDir dir;
  const Case c = read_text(dir, "ball_drop", small_mill(dir.file("out")));
  CoupledSystem sys = coupled_system(c);
  const double r = 0.008, v = 1.0, R_top = 0.3 - 0.04;
  one_ball_above_bottom_lifter(sys.model.setup, R_top, r, v);
  const int n = sys.coupler->plan().charge_steps_per_exchange;
  const double dt = sys.model.setup.time_step;
  const double ball_momentum = 4.0 / 3.0 * M_PI * r * r * r * 7800 * v;

  auto drop = [&](bool deformable) -> DropResult {
    auto solver = charge::make_charge_solver(sys.model.setup, charge::Backend::cpu);
    DropResult d;
    const Vec3 v0 = solver->snapshot().velocity[0];
    const double mass = solver->snapshot().mass[0];
    double given_so_far[3] = {0, 0, 0};
    for (int e = 0; e < 4000; ++e) {
      std::array<double, 3> given{};
      if (deformable) {
        sys.coupler->exchange(*solver, 0.0, 0.0);
        const auto imp = sys.coupler->last_exchange();
        given = imp.given_by_charge;
        const double scale = std::hypot(given[0], given[1], given[2]) + 1e-30;
        for (int k = 0; k < 3; ++k)
          EXPECT_NEAR(imp.received_by_liner[k], given[k], 1e-12 * scale) << "exchange " << e;
      } else {
        solver->advance(n);
        for (const Vec3& j : solver->take_vertex_impulse()) {
          given[0] += j.x;
          given[1] += j.y;
          given[2] += j.z;
        }
      }
      for (int k = 0; k < 3; ++k)
        given_so_far[k] += given[k];
      // The shell does not turn: shell frame = inertial frame. The ball's momentum has taken
      // every force but the last step's (leapfrog: it enters the next velocity update), and the
      // wall has received every one: m (v - v0) + dt F_last = -(impulse on the wall).
      const charge::ParticleSnapshot p = solver->snapshot();
      const Vec3 after = p.velocity[0], f = p.force[0];
      const double dp[3] = {mass * (after.x - v0.x) + dt * f.x, mass * (after.y - v0.y) + dt * f.y,
                            mass * (after.z - v0.z) + dt * f.z};
      const double scale = std::hypot(given[0], given[1], given[2]);
      for (int k = 0; k < 3; ++k)
        if (std::abs(dp[k] + given_so_far[k]) > tolerance_for(ball_momentum)) {
          ADD_FAILURE() << "exchange " << e << ": the ball's momentum change " << dp[k]
                        << " and the wall's impulse " << given_so_far[k] << " (component " << k
                        << ") do not balance";
          return d;
        }
      if (scale > 0) {
        ++d.contact_exchanges;
        d.peak_force = std::max(d.peak_force, scale / (n * dt));
      }
      if (d.contact_exchanges > 0 && scale == 0 && after.y > 0) {
        d.rebound_speed = after.y;
        break;
      }
    }
    return d;
  };
  const DropResult rigid = drop(false);
  const DropResult soft = drop(true);
  std::printf(
      "  rigid: contact %d exchanges, peak %.1f N, rebound %.4f m/s; rubber: %d exchanges, peak "
      "%.1f N, "
      "rebound %.4f m/s\n",
      rigid.contact_exchanges, rigid.peak_force, rigid.rebound_speed, soft.contact_exchanges,
      soft.peak_force, soft.rebound_speed);
  ASSERT_GT(rigid.rebound_speed, 0.0);
  ASSERT_GT(soft.rebound_speed, 0.0);
  // A softer wall is a softer spring in series with the contact: a longer impact. Its dashpot
  // then sees less of the approach speed, so less is dissipated: the ball comes back faster.
  EXPECT_GT(soft.contact_exchanges, rigid.contact_exchanges);
  EXPECT_GT(soft.rebound_speed, rigid.rebound_speed);
  // What the ball kept plus what the rubber holds never exceeds what it brought.
  const double brought = 0.5 * ball_momentum * v;
  const double kept = 0.5 * ball_momentum / v * soft.rebound_speed * soft.rebound_speed;
  const structure::EnergyReport e = sys.coupler->liner().energies();
  std::printf(
      "  n = %d charge steps of %.3e s per exchange; ball brought %.4g J, kept %.4g J, rubber "
      "holds %.4g J\n",
      n, dt, brought, kept, e.kinetic + e.strain);
  EXPECT_LE(kept + e.kinetic + e.strain, brought * (1 + 1e-3));
}

TEST(CoupledExchange, ChargeAtRestIsCarriedByTheBoltedFaceAndMatchesStatics) {
  const TestWorkDir dir;
  const Case c = read_text(
      dir, "at_rest",
      small_mill(dir.file("out"), "subsection Structure\n  set Rayleigh alpha = 300\nend\n"));
  CoupledSystem sys = coupled_system(c);
  // The liner under its own weight alone (the deal.II model's static solve): the reaction it puts
  // on the shell without charge.
  exchange::LinerOutputModel mirror(*sys.coupler);
  structure::LinerModel& statics = mirror.model();
  statics.set_frame(structure::FrameState{});
  statics.set_surface_forces(
      std::vector<double>(3 * statics.contact_surface().vertex_count(), 0.0));
  statics.solve_static();
  const structure::Vector3 own_weight = statics.bolted_face_reaction();
  const structure::ExplicitLiner& liner = sys.coupler->liner();

  auto solver = charge::make_charge_solver(sys.model.setup, charge::Backend::cpu);
  const int n = sys.coupler->plan().charge_steps_per_exchange;
  const double dt = sys.model.setup.time_step;
  const int settle = int(0.5 / (n * dt)), window = int(0.05 / (n * dt));
  std::vector<double> mean_forces(3 * liner.contact_surface().vertex_count(), 0.0);
  std::vector<double> dynamic_positions(mean_forces.size(), 0.0);
  structure::Vector3 reaction{0, 0, 0};
  for (int e = 0; e < settle + window; ++e) {
    sys.coupler->exchange(*solver, 0.0, 0.0);
    if (e < settle)
      continue;
    const std::vector<double>& f = liner.surface_forces();
    const std::vector<double> x = liner.surface_positions();
    for (std::size_t i = 0; i < f.size(); ++i) {
      mean_forces[i] += f[i] / window;
      dynamic_positions[i] += x[i] / window;
    }
    mirror.sync();
    const structure::Vector3 b = statics.bolted_face_reaction();
    for (int k = 0; k < 3; ++k)
      reaction[k] += b[k] / window;
  }
  double weight = 0;
  const charge::ParticleSnapshot p = solver->snapshot();
  for (double m : p.mass)
    weight += m * 9.81;
  const double carried = -(reaction[1] - own_weight[1]);
  std::printf(
      "  charge weight %.3f N, carried by the bolted face %.3f N (%.3f%%), sideways %.3g N\n",
      weight, carried, 100 * (carried / weight - 1), reaction[0] - own_weight[0]);
  EXPECT_NEAR(carried, weight, 0.005 * weight);
  EXPECT_NEAR(reaction[0] - own_weight[0], 0.0, 0.005 * weight);

  // The settled liner (time-averaged) against a static solve under the same time-averaged
  // contact forces.
  statics.set_surface_forces(mean_forces);
  statics.solve_static();
  const std::vector<double> static_positions = statics.surface_positions();
  const structure::ContactSurface& s = liner.contact_surface();
  double largest = 0, worst = 0;
  for (std::size_t i = 0; i < s.vertex_count(); ++i) {
    double u2 = 0, d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double u = static_positions[3 * i + k] - s.reference_position[i][k];
      u2 += u * u;
      const double d = dynamic_positions[3 * i + k] - static_positions[3 * i + k];
      d2 += d * d;
    }
    largest = std::max(largest, std::sqrt(u2));
    worst = std::max(worst, std::sqrt(d2));
  }
  std::printf("  largest static displacement %.4g mm; dynamic - static at most %.4g mm\n",
              1e3 * largest, 1e3 * worst);
  ASSERT_GT(largest, 0.0);
  EXPECT_LT(worst, 0.01 * largest);
}

TEST(CoupledExchange, ChargeAtRestOnTheRingShellIsWeighedByItsSensors) {
  // The same charge at rest with the steel ring behind the bolted face: the bolted face puts the
  // charge's and the liner's weight on the ring, and the ring's accelerometers read gravity as an
  // accelerometer at rest does (the specific force -g along their axes).
  const TestWorkDir dir;
  const Case c = read_text(dir, "at_rest_ring",
                           small_mill(dir.file("out"),
                                      "subsection Structure\n  set Rayleigh alpha = 300\nend\n"
                                      "subsection Shell\n  set Model = ring\n"
                                      "  set Damping ratio = 0.05\n"
                                      "  set Sensor positions = 0, 90, 180, 270\nend\n"));
  CoupledSystem sys = coupled_system(c);
  const structure::ExplicitLiner& liner = sys.coupler->liner();
  ASSERT_NE(liner.shell(), nullptr);
  ShellSensors sensors(c, liner);
  auto solver = charge::make_charge_solver(sys.model.setup, charge::Backend::cpu);
  const int n = sys.coupler->plan().charge_steps_per_exchange;
  const double dt = sys.model.setup.time_step;
  const int settle = int(0.5 / (n * dt)), window = int(0.05 / (n * dt));
  double carried[2] = {0, 0};
  for (int e = 0; e < settle + window; ++e) {
    sys.coupler->exchange(*solver, 0.0, 0.0);
    if (e < settle)
      continue;
    const std::vector<double>& f = liner.shell_interface_forces();
    for (std::size_t j = 0; j < f.size() / 2; ++j)
      for (int k = 0; k < 2; ++k)
        carried[k] += f[2 * j + std::size_t(k)] / window;
    sensors.sample((e + 1) * n * dt, 0.0);
  }
  double weight = liner.mass() * 9.81;
  for (double m : solver->snapshot().mass)
    weight += m * 9.81;
  std::printf("  charge and liner weight %.3f N, on the ring %.3f N, sideways %.3g N\n", weight,
              -carried[1], carried[0]);
  EXPECT_NEAR(-carried[1], weight, 0.005 * weight);
  EXPECT_NEAR(carried[0], 0.0, 0.005 * weight);
  // Sensor angles 0, 90, 180, 270: 9 o'clock, bottom, 3 o'clock, top; radial outward, tangential
  // along the rotation (counterclockwise): down at 9 o'clock, up at 3 o'clock.
  const double radial[4] = {0.0, -9.81, 0.0, 9.81}, tangential[4] = {-9.81, 0.0, 9.81, 0.0};
  for (const ShellSensorRecord& r : sensors.sensors()) {
    auto mean = [](const std::vector<double>& v) {
      double m = 0;
      for (double x : v)
        m += x / double(v.size());
      return m;
    };
    EXPECT_NEAR(mean(r.acceleration_radial), radial[r.index], 0.05) << "sensor " << r.index;
    EXPECT_NEAR(mean(r.acceleration_tangential), tangential[r.index], 0.05) << "sensor " << r.index;
    EXPECT_EQ(r.time.size(), std::size_t(window));
  }
  // The bottom bolt is pressed (the charge pushes the liner out), the top one barely loaded.
  const double bottom = sensors.sensors()[1].bolt_load.back(),
               top = sensors.sensors()[3].bolt_load.back();
  EXPECT_LT(bottom, 0.0);
  EXPECT_LT(std::abs(top), std::abs(bottom));
}

TEST(CoupledExchange, PulpAndChargeAtRestOnTheRubberAreWeighedByTheRing) {
  // The pulp on a deformable liner: a bed of 10 mm balls at rest, its voids filled with a pulp
  // (Slurry/Model = sph) whose walls are the rubber's surface. The bolted face puts the weight
  // of the liner, the balls and the pulp on the ring (the pulp's own through its pressure on
  // the rubber, the balls' buoyancy back on the pulp), and every exchange the liner takes
  // exactly what the charge and the pulp put on its surface.
  const TestWorkDir dir;
  std::string text = small_mill(dir.file("out"),
                                "subsection Structure\n  set Rayleigh alpha = 300\nend\n"
                                "subsection Shell\n  set Model = ring\n"
                                "  set Damping ratio = 0.05\nend\n"
                                "subsection Slurry\n  set Model = sph\n"
                                "  set Particle spacing = 0.006\nend\n");
  text.replace(text.find("0.016:1:steel"), 13, "0.010:1:steel");
  const Case c = read_text(dir, "pulp_at_rest", text);
  CoupledSystem sys = coupled_system(c);
  const structure::ExplicitLiner& liner = sys.coupler->liner();
  ASSERT_NE(liner.shell(), nullptr);
  SlurryCoupler slurry(c, sys.model, charge::Backend::cpu, sys.coupler.get());
  auto solver = charge::make_charge_solver(sys.model.setup, charge::Backend::cpu);
  const int n = sys.coupler->plan().charge_steps_per_exchange;
  const double dt = sys.model.setup.time_step;
  for (int e = 0; e < int(0.2 / (n * dt)); ++e)
    sys.coupler->exchange(*solver, 0.0, 0.0);
  slurry.fill(*solver);
  ASSERT_TRUE(slurry.filled());
  EXPECT_EQ(slurry.charge_steps_per_fluid_step() % n, 0);

  const long long settle = int(0.09 / (n * dt)), window = int(0.03 / (n * dt));
  long long exchanges = 0;
  double carried[2] = {0, 0}, pulp_load[3] = {0, 0, 0}, worst = 0;
  slurry.advance(*solver, (settle + window) * n, 0.0, [&](long long steps) {
    for (long long k = 0; k < steps / n; ++k, ++exchanges) {
      sys.coupler->exchange(*solver, 0.0, 0.0);
      const ExchangeImpulse imp = sys.coupler->last_exchange();
      for (int a = 0; a < 3; ++a)
        worst = std::max(worst, std::abs(imp.received_by_liner[std::size_t(a)] -
                                         imp.given_by_charge[std::size_t(a)] -
                                         imp.given_by_pulp[std::size_t(a)]));
      if (exchanges < settle)
        continue;
      for (int a = 0; a < 3; ++a)
        pulp_load[a] += imp.given_by_pulp[std::size_t(a)] / (window * n * dt);
      const std::vector<double>& f = liner.shell_interface_forces();
      for (std::size_t j = 0; j < f.size() / 2; ++j)
        for (int a = 0; a < 2; ++a)
          carried[a] += f[2 * j + std::size_t(a)] / double(window);
    }
  });
  ASSERT_EQ(exchanges, settle + window);
  double balls = 0;
  for (double m : solver->snapshot().mass)
    balls += m * 9.81;
  const double pulp = slurry.volume() * c.slurry.pulp_density * 9.81;
  const double weight = liner.mass() * 9.81 + balls + pulp;
  std::printf(
      "  liner, balls and pulp weigh %.3f N (pulp %.3f N), on the ring %.3f N, sideways %.3g N; "
      "the pulp's load on the rubber %.3f N down (%.3g sideways, %.3g along the axis); the "
      "exchanges' momentum mismatch %.3g N s at most\n",
      weight, pulp, -carried[1], carried[0], -pulp_load[1], pulp_load[0], pulp_load[2], worst);
  EXPECT_NEAR(-carried[1], weight, 0.01 * weight);
  EXPECT_NEAR(carried[0], 0.0, 0.01 * weight);
  // The pulp's load on the rubber: its weight and the balls' buoyancy (the balls' volume in
  // the pulp times its density and g), held by its pressure on the liner.
  EXPECT_GT(-pulp_load[1], 0.9 * pulp);
  EXPECT_NEAR(pulp_load[0], 0.0, 0.05 * pulp);
  EXPECT_LT(worst, 1e-12 * weight * window * n * dt);
}

TEST(SlurryInTheMill, OneWayPulpAtRestIsCarriedByTheWallsAndLeavesTheBallsAlone) {
  // A bed of 16 mm balls at rest on the rigid liner, its voids filled with pulp that flows
  // through the charge as a porous medium (Slurry/Coupling = one-way porous): the walls carry
  // the pulp's weight alone (two-way, the balls' buoyancy would add half again as much as the
  // bed's voids hold of it, and more), and no force reaches the balls. The pulp drains through
  // the resisting bed into its hydrostatic state more slowly than it does two-way: it is given
  // 0.25 s after the fill before the walls' load is averaged.
  const TestWorkDir dir;
  std::string text = small_mill(dir.file("out"),
                                "subsection Slurry\n  set Model = sph\n"
                                "  set Particle spacing = 0.008\n"
                                "  set Coupling = one-way porous\nend\n");
  auto set = [&](const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
  };
  set("set Liner = deformable", "set Liner = rigid");
  set("set Length = 0.06", "set Length = 0.08");  // a porosity length over the balls' diameter
  set("set Axial element size = 0.03", "set Axial element size = 0.04");
  const Case c = read_text(dir, "one_way_at_rest", text);
  const meshes::SurfaceMesh wall = rigid_liner_wall(c);
  const MillModel model = build_mill_model(c.mill, &wall);
  SlurryCoupler slurry(c, model, charge::Backend::cpu);
  auto solver = charge::make_charge_solver(model.setup, charge::Backend::cpu);
  const double dt = model.setup.time_step;
  solver->advance((long long)(0.2 / dt));
  slurry.fill(*solver);
  ASSERT_TRUE(slurry.filled());
  EXPECT_NE(slurry.description().find("one-way"), std::string::npos) << slurry.description();
  const int n = slurry.charge_steps_per_fluid_step();
  const long long settle = (long long)(0.25 / (n * dt)), window = (long long)(0.03 / (n * dt));
  Vec3 load{0, 0, 0};
  long long fluid_steps = 0;
  slurry.advance(*solver, (settle + window) * n, 0.0, [&](long long steps) {
    solver->advance(steps);
    if (steps == n && ++fluid_steps > settle)
      load += (charge::real(1) / charge::real(window)) * slurry.fluid()->wall_load().total_force;
  });
  EXPECT_TRUE(solver->save_state().external_force.empty());
  const double pulp = slurry.volume() * c.slurry.pulp_density * 9.81;
  std::printf("  the pulp weighs %.3f N; the walls carry %.3f N down, %.3g N sideways\n", pulp,
              -double(load.y), double(load.x));
  EXPECT_NEAR(-load.y, pulp, 0.01 * pulp);
  EXPECT_NEAR(load.x, 0.0, 0.01 * pulp);
}

std::string run_error(const Case& c) {
  try {
    run_mill(c, false);
  } catch (const CaseInputError& e) {
    return e.what();
  }
  return "";
}

TEST(CoupledRun, StructureStepAboveTheStableOneIsAnErrorWithTheStableValue) {
  const TestWorkDir dir;
  const std::string out = dir.file("out");
  const Case c = read_text(
      dir, "too_long",
      small_mill(out, "subsection Coupling\n  set Charge steps per exchange = 5000\nend\n"));
  const std::string e = run_error(c);
  EXPECT_NE(e.find("Coupling/Charge steps per exchange"), std::string::npos) << e;
  EXPECT_NE(e.find("above the stable step"), std::string::npos) << e;
  EXPECT_NE(e.find("the largest n allowed"), std::string::npos) << e;
  EXPECT_NE(e.find("cells alone forbid"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(out + "/result.h5"));
}

TEST(CoupledRun, BadSensorsAndMismatchedMeshesAreClearErrors) {
  const TestWorkDir dir;
  const std::string out = dir.file("out");
  // A lifter that does not exist: the case itself is bad.
  try {
    read_text(dir, "bad_lifter",
              small_mill(out, "subsection Sensors\n  set Lifters = 0, 7\nend\n"));
    ADD_FAILURE() << "no error for lifter 7 of 6";
  } catch (const CaseInputError& e) {
    EXPECT_NE(std::string(e.what()).find("Sensors/Lifters"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  // A strain gauge in the air, beside the lifter.
  std::string e = run_error(read_text(
      dir, "gauge_outside",
      small_mill(out, "subsection Sensors\n  set Strain gauge position = 0.05, 0.02\nend\n")));
  EXPECT_NE(e.find("Sensors/Strain gauge position"), std::string::npos) << e;
  EXPECT_NE(e.find("outside the rubber"), std::string::npos) << e;
  e = run_error(
      read_text(dir, "stress_outside",
                small_mill(out, "subsection Sensors\n  set Stress points = 0:0.2\nend\n")));
  EXPECT_NE(e.find("Sensors/Stress points"), std::string::npos) << e;
  // The liner on a CUDA device where there is none.
  if (!structure::explicit_liner_cuda_available()) {
    e = run_error(read_text(dir, "no_device",
                            small_mill(out, "subsection Structure\n  set Backend = cuda\nend\n")));
    EXPECT_NE(e.find("Structure/Backend"), std::string::npos) << e;
    EXPECT_NE(e.find("CUDA device"), std::string::npos) << e;
  }
  // A .msh of another liner (lifters 0.03 m high) under this case's profile (0.04 m).
  const Case other = read_text(
      dir, "other_liner", small_mill(out, "subsection Liner\n  set Lifter height = 0.03\nend\n"));
  const fs::path msh = dir.path() / "other.msh";
  meshes::write_gmsh(build_liner_mesh(other), msh.string());
  e = run_error(read_text(
      dir, "mismatch",
      small_mill(out, "subsection Liner mesh\n  set Gmsh file = " + msh.string() + "\nend\n")));
  EXPECT_NE(e.find("Liner mesh/Gmsh file"), std::string::npos) << e;
  EXPECT_NE(e.find("not the charge's wall"), std::string::npos) << e;
  // A periodic charge slice on free axial faces.
  e = run_error(
      read_text(dir, "free_axial",
                small_mill(out, "subsection Structure\n  set Axial constraint = free\nend\n")));
  EXPECT_NE(e.find("Structure/Axial constraint"), std::string::npos) << e;
  // A periodic liner slice between end walls.
  e = run_error(
      read_text(dir, "periodic_liner_end_walls",
                small_mill(out,
                           "subsection Structure\n  set Axial constraint = periodic\nend\n"
                           "subsection Mill\n  set Axial boundary = end walls\nend\n")));
  EXPECT_NE(e.find("Structure/Axial constraint"), std::string::npos) << e;
  EXPECT_NE(e.find("periodic charge"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(out + "/result.h5"));
}

}  // namespace
}  // namespace tumbler::coupling
