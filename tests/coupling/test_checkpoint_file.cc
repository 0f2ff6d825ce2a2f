// A coupled run's state in a checkpoint file (checkpoint_file.h): written between two exchanges,
// read back into a charge and a coupler built afresh from the same case, the run continues the
// same bit for bit; files that do not fit are refused naming why, and an earlier checkpoint stays
// whole while the next one is written.

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "coupled_system.h"
#include "small_mill_case.h"
#include "tumbler/charge/charge_solver.h"
#include "tumbler/coupling/io/checkpoint_file.h"
#include "tumbler/coupling/io/result_file.h"

namespace tumbler::coupling {
namespace {

using namespace test;
namespace fs = std::filesystem;

constexpr double kOmega = 2.0;  // rad/s: the frames turn

void exchange(CoupledSystem& sys, charge::ChargeSolver& solver, int exchanges) {
  for (int e = 0; e < exchanges; ++e)
    sys.coupler->exchange(solver, kOmega, 0.0);
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

io::RunCheckpoint checkpoint_of(const cases::Case& c,
                                const std::string& text,
                                const charge::ChargeSolver& solver,
                                const CoupledSystem& sys) {
  io::RunCheckpoint cp;
  cp.case_source = c.source;
  cp.case_text = text;
  cp.charge = solver.save_state();
  cp.coupler = sys.coupler->save_state();
  return cp;
}

std::string ring_shell() {
  return "subsection Shell\n  set Model = ring\nend\n";
}

TEST(RunCheckpoint, ACoupledRunResumedFromItsFileIsTheUninterruptedOneBitForBit) {
  for (const bool ring : {false, true}) {
    SCOPED_TRACE(ring ? "with the steel ring" : "on the fixed bolted face");
    const TestWorkDir dir;
    const std::string text = small_mill(dir.file("out"), ring ? ring_shell() : "");
    const cases::Case c = read_text(dir, "resume", text);
    CoupledSystem a = coupled_system(c);
    auto solver_a = charge::make_charge_solver(a.model.setup, charge::Backend::cpu);
    solver_a->set_shell_omega(kOmega);
    exchange(a, *solver_a, 400);  // the fill falling onto the turning rubber
    const std::string file = dir.file("run.checkpoint.h5");
    io::write_checkpoint(file, checkpoint_of(c, text, *solver_a, a));
    exchange(a, *solver_a, 400);

    const io::RunCheckpoint back = io::read_checkpoint(file);
    EXPECT_EQ(back.case_text, text);
    EXPECT_EQ(back.case_source, c.source);
    ASSERT_TRUE(back.coupler.has_value());
    CoupledSystem b = coupled_system(read_text(dir, "resumed", back.case_text));
    auto solver_b = charge::make_charge_solver(b.model.setup, charge::Backend::cpu);
    solver_b->restore_state(back.charge);
    b.coupler->restore_state(*back.coupler);
    exchange(b, *solver_b, 400);

    const charge::ParticleSnapshot pa = solver_a->snapshot(), pb = solver_b->snapshot();
    EXPECT_TRUE(same_bits(pa.position, pb.position));
    EXPECT_TRUE(same_bits(pa.velocity, pb.velocity));
    EXPECT_TRUE(same_bits(pa.spin, pb.spin));
    EXPECT_EQ(solver_a->time(), solver_b->time());
    EXPECT_EQ(solver_a->shell_angle(), solver_b->shell_angle());
    EXPECT_EQ(solver_a->take_mean_wall_torque(), solver_b->take_mean_wall_torque());
    const structure::ExplicitLiner &la = a.coupler->liner(), &lb = b.coupler->liner();
    EXPECT_TRUE(same_bits(la.displacements(), lb.displacements()));
    EXPECT_TRUE(same_bits(la.velocities(), lb.velocities()));
    EXPECT_TRUE(same_bits(la.surface_forces(), lb.surface_forces()));
    EXPECT_EQ(la.step_count(), lb.step_count());
    const structure::EnergyReport ea = la.energies(), eb = lb.energies();
    EXPECT_EQ(ea.kinetic, eb.kinetic);
    EXPECT_EQ(ea.strain, eb.strain);
    EXPECT_EQ(ea.external_work, eb.external_work);
    EXPECT_EQ(ea.damping_dissipation, eb.damping_dissipation);
    EXPECT_EQ(ea.body_force_work, eb.body_force_work);
    double da = 0, db = 0;
    EXPECT_TRUE(
        same_bits(a.coupler->take_sensor_impulse(&da), b.coupler->take_sensor_impulse(&db)));
    EXPECT_EQ(da, db);
    if (ring) {
      EXPECT_TRUE(same_bits(la.shell()->state(), lb.shell()->state()));
    }
    // The run did something worth resuming: balls on the rubber, the rubber deflected.
    double u_max = 0;
    for (double u : la.displacements())
      u_max = std::max(u_max, std::abs(u));
    EXPECT_GT(u_max, 1e-6);
  }
}

TEST(RunCheckpoint, ACheckpointThatDoesNotFitIsRefusedNamingWhy) {
  const TestWorkDir dir;
  const std::string text = small_mill(dir.file("out"));
  const cases::Case c = read_text(dir, "case", text);
  CoupledSystem sys = coupled_system(c);
  auto solver = charge::make_charge_solver(sys.model.setup, charge::Backend::cpu);
  exchange(sys, *solver, 20);
  const std::string file = dir.file("run.checkpoint.h5");
  io::write_checkpoint(file, checkpoint_of(c, text, *solver, sys));

  auto refused = [](const std::function<void()>& f, const std::string& says) {
    try {
      f();
      ADD_FAILURE() << "accepted; expected an error saying '" << says << "'";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  // Not there, not HDF5, cut short, not a checkpoint.
  refused([&] { io::read_checkpoint(dir.file("none.h5")); }, "none.h5");
  std::ofstream(dir.file("text.h5")) << "not a checkpoint\n";
  refused([&] { io::read_checkpoint(dir.file("text.h5")); }, "text.h5");
  {
    const auto size = fs::file_size(file);
    fs::copy_file(file, dir.file("cut.h5"));
    fs::resize_file(dir.file("cut.h5"), size / 2);
  }
  refused([&] { io::read_checkpoint(dir.file("cut.h5")); }, "cut.h5");
  {
    io::ResultFile other(dir.file("result.h5"));
    other.write_vector("/time_series/power", std::vector<double>{1.0});
    other.finalize();
  }
  refused([&] { io::read_checkpoint(dir.file("result.h5")); }, "not a Tumbler checkpoint");

  // Another case: a finer liner mesh, and a steel ring where the checkpoint has none.
  const io::RunCheckpoint back = io::read_checkpoint(file);
  const cases::Case finer = read_text(
      dir, "finer",
      small_mill(dir.file("out"), "subsection Liner mesh\n  set Axial element size = 0.02\nend\n"));
  CoupledSystem other = coupled_system(finer);
  refused([&] { other.coupler->restore_state(*back.coupler); }, "another mesh");
  CoupledSystem with_ring =
      coupled_system(read_text(dir, "ring", small_mill(dir.file("out"), ring_shell())));
  refused([&] { with_ring.coupler->restore_state(*back.coupler); }, "without a shell");

  // A checkpoint being written leaves the last complete one whole until it replaces it.
  {
    io::ResultFile next(file, io::ResultFile::EarlierFile::keep);
    next.write_vector("/half/written", std::vector<double>{1.0});
  }  // the write stops before finalize, as a killed run's would
  EXPECT_TRUE(fs::exists(file + ".partial"));
  EXPECT_EQ(io::read_checkpoint(file).case_text, text);
}

// A slurry's state (the SPH fluid with its porous field, the coupler's running average and
// record) and the files a case names go through the file unchanged, to the bit.
TEST(RunCheckpoint, ASlurrysStateAndTheCasesFilesComeBackAsTheyWent) {
  const TestWorkDir dir;
  charge::SphFluidSetup s;
  s.particle_spacing = 0.01;
  s.domain_max = charge::Vec3{charge::real(0.1), charge::real(0.1), charge::real(0.1)};
  s.periodic[0] = s.periodic[1] = s.periodic[2] = true;
  s.gravity = charge::Vec3{0, 0, 0};
  s.max_flow_speed = 0.5;
  s.position = charge::sph_fill_box(charge::Vec3{0, 0, 0}, s.domain_max, 0.01);
  s.velocity.assign(s.position.size(), charge::Vec3{charge::real(0.01), 0, 0});
  auto fluid = charge::make_sph_fluid(s, charge::Backend::cpu);
  charge::SphPorousField field;
  field.radial = 2;
  field.angular = 3;
  field.outer_radius = 0.2;
  field.diameter = 0.012;
  field.solid_fraction = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  field.solid_velocity.assign(6, charge::Vec3{charge::real(0.1), charge::real(-0.2), 0});
  fluid->set_porous_field(field);
  fluid->advance(7);

  io::RunCheckpoint cp;
  cp.case_source = "case.prm";
  cp.case_text = "subsection Slurry\n  set Model = sph\nend\n";
  cp.input_files = {{"Liner/Extra walls STL", "/somewhere/walls.stl", {'s', 'o', 'l', 'i', 'd'}}};
  exchange::SlurryCouplerState st;
  st.filled = true;
  st.fluid = fluid->save_state();
  st.steps_per_fluid_step = 3;
  st.pending = 2;
  st.torque_time = 0.25;
  st.torque_sum = -1.5;
  st.record.time = {0.1, 0.2};
  st.record.torque = {-3, -4};
  st.record.power = {12, 16};
  st.record.max_speed = {0.5, 0.6};
  st.porous_fraction = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  st.porous_momentum.assign(18, 0.01);
  st.porous_refreshed_at = 0.125;
  cp.slurry = st;
  const std::string file = dir.file("slurry.h5");
  io::write_checkpoint(file, cp);
  const io::RunCheckpoint back = io::read_checkpoint(file);

  ASSERT_EQ(back.input_files.size(), 1u);
  EXPECT_EQ(back.input_files[0].parameter, "Liner/Extra walls STL");
  EXPECT_EQ(back.input_files[0].path, "/somewhere/walls.stl");
  EXPECT_EQ(back.input_files[0].bytes, cp.input_files[0].bytes);
  ASSERT_TRUE(back.slurry);
  const exchange::SlurryCouplerState& b = *back.slurry;
  EXPECT_TRUE(b.filled);
  EXPECT_EQ(b.steps_per_fluid_step, 3);
  EXPECT_EQ(b.pending, 2);
  EXPECT_EQ(b.torque_sum, -1.5);
  EXPECT_EQ(b.record.power, st.record.power);
  EXPECT_EQ(b.record.max_speed, st.record.max_speed);
  EXPECT_EQ(b.porous_momentum, st.porous_momentum);
  EXPECT_EQ(b.porous_refreshed_at, 0.125);
  const charge::SphFluidState &x = st.fluid, &y = b.fluid;
  EXPECT_EQ(y.steps, 7);
  EXPECT_EQ(y.time, x.time);
  EXPECT_EQ(y.step.chosen, x.step.chosen);
  EXPECT_EQ(y.step.sound_speed, x.step.sound_speed);
  EXPECT_EQ(y.fluid, x.fluid);
  EXPECT_TRUE(same_bits(y.position, x.position));
  EXPECT_TRUE(same_bits(y.velocity, x.velocity));
  EXPECT_TRUE(same_bits(y.acceleration, x.acceleration));
  EXPECT_TRUE(same_bits(y.coupling_acceleration, x.coupling_acceleration));
  EXPECT_TRUE(same_bits(y.density, x.density));
  EXPECT_TRUE(same_bits(y.voidage, x.voidage));
  EXPECT_TRUE(same_bits(y.id, x.id));
  EXPECT_EQ(y.porous.radial, 2);
  EXPECT_EQ(y.porous.angular, 3);
  EXPECT_EQ(y.porous.diameter, 0.012);
  EXPECT_TRUE(same_bits(y.porous.solid_fraction, x.porous.solid_fraction));
  EXPECT_TRUE(same_bits(y.porous.solid_velocity, x.porous.solid_velocity));
  // And the fluid goes on from it as it would have.
  auto restored = charge::restore_sph_fluid(s, y, charge::Backend::cpu);
  fluid->advance(5);
  restored->advance(5);
  EXPECT_TRUE(same_bits(restored->snapshot().velocity, fluid->snapshot().velocity));
}

}  // namespace
}  // namespace tumbler::coupling
