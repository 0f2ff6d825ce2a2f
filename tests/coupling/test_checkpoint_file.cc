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

}  // namespace
}  // namespace tumbler::coupling
