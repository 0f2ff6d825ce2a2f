// The explicit liner's host side: time step, mass scaling, frame, work counters and energies; the
// backend (explicit_liner_core.h) holds the arrays and runs the loops.

#include "tumbler/structure/explicit/explicit_liner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "explicit_liner_core.h"
#include "tumbler/structure/explicit_step_rules.h"

namespace tumbler::structure {

std::unique_ptr<ExplicitLiner::Core> make_cpu_explicit_core(const ExplicitLinerSetup& setup);
#if defined(TUMBLER_HAVE_CUDA)
std::unique_ptr<ExplicitLiner::Core> make_cuda_explicit_core(const ExplicitLinerSetup& setup);
bool explicit_liner_cuda_device_present();
#endif

bool explicit_liner_cuda_available() {
#if defined(TUMBLER_HAVE_CUDA)
  return explicit_liner_cuda_device_present();
#else
  return false;
#endif
}

namespace {

/// Steps a device runs between two reads of its inverted-cell count by default: an inversion
/// stops a run this many steps late at most, with the state of the step before it.
constexpr std::uint64_t kDeviceInversionCheckSteps = 64;

}  // namespace

struct ExplicitLiner::State {
  ExplicitLinerSetup setup;
  execution::Backend backend;
  double dt = 0.0, dt_previous = 0.0, t = 0.0;
  std::uint64_t steps = 0;
  std::uint64_t revision = 0;           ///< counts the changes of u (steps and set displacements)
  std::uint64_t steps_since_start = 0;  ///< steps since the velocity was last set
  bool started = false;  ///< false until the first step (which advances v by half a step)
  FrameState frame;
  Vector3 frame_gravity{0.0, -9.81, 0.0};  ///< R(-theta) g
  // The work counters and the last step's powers are the backend's (Core::work_counters).
  double added_mass = 0.0;
  /// The host's copy of the surface forces; stale after surface_forces_written until read.
  mutable std::vector<double> surface_forces;
  mutable bool surface_forces_on_host = true;
  mutable double strain_at_reset = 0.0;
  mutable bool strain_reset_pending = false;

  // A step where the verdict is not read at once (a device: inversion_check_steps) leaves its
  // inverted-cell count in the backend, and a step after an inversion leaves the state as it
  // was. `checked` is the clock when the unread steps began, from which check_inversion puts it
  // back to the step that inverted.
  struct Clock {
    double t = 0, dt_previous = 0;
    std::uint64_t steps = 0, steps_since_start = 0;
    bool started = false;
  } checked;
  std::uint64_t unchecked_steps = 0;
  std::uint64_t inversion_check_steps = 1;

  // The ring shell: the bolted face's forces on it, and the work of its steel's body force and of
  // its modal damping, counted as the liner's (to t_n + dt/2; energies() takes the half step back).
  std::unique_ptr<RingShell> shell;
  std::vector<double> shell_forces;
  EnergyReport shell_work;
  RingPowers shell_last_power;
  double shell_seconds = 0.0;

  NodeOscillator oscillator(std::size_t n, double k, double c) const {
    return node_oscillator(setup.cell_stiffness[n], setup.options,
                           setup.surface_vertex_of_node[n] >= 0, k, c);
  }
};

namespace {

std::unique_ptr<ExplicitLiner::Core> make_core(const ExplicitLinerSetup& setup,
                                               execution::Backend backend) {
  if (backend == execution::Backend::cpu)
    return make_cpu_explicit_core(setup);
#if defined(TUMBLER_HAVE_CUDA)
  if (!explicit_liner_cuda_device_present())
    throw std::invalid_argument(
        "explicit liner: the CUDA backend was asked for, but this machine has no CUDA device");
  return make_cuda_explicit_core(setup);
#else
  throw std::invalid_argument(
      "explicit liner: the CUDA backend was asked for, but this build has no CUDA (configure with "
      "TUMBLER_CUDA=ON on a machine with the CUDA toolkit)");
#endif
}

}  // namespace

ExplicitLiner::ExplicitLiner(ExplicitLinerSetup setup, execution::Backend backend)
    : state_(std::make_unique<State>()) {
  state_->setup = std::move(setup);
  state_->backend = backend;
  state_->surface_forces.assign(3 * state_->setup.surface.vertex_count(), 0.0);
  core_ = make_core(state_->setup, backend);
  // The host reads the verdict at once, where it costs nothing.
  state_->inversion_check_steps =
      backend == execution::Backend::cuda ? kDeviceInversionCheckSteps : 1;
  const ExplicitLinerSetup& st = state_->setup;
  if (!st.driven_node.empty()) {
    RingInterface ring;
    ring.radius = st.bolted_face_radius;
    ring.slice_length = st.slice_length;
    for (std::uint32_t k : st.driven_node) {
      const Vector3& x = st.reference_position[k];
      ring.angle.push_back(std::atan2(x[1], x[0]));
      ring.node_mass += st.mass[k];
    }
    state_->shell = std::make_unique<RingShell>(st.options.shell, std::move(ring));
  }
  set_frame(FrameState{});
}

ExplicitLiner::ExplicitLiner(const meshes::HexMesh& mesh,
                             const std::array<MaterialParameters, 3>& materials,
                             const StructureOptions& options,
                             execution::Backend backend)
    : ExplicitLiner(make_explicit_liner_setup(mesh, materials, options), backend) {}

ExplicitLiner::~ExplicitLiner() = default;

execution::Backend ExplicitLiner::backend() const {
  return state_->backend;
}
const ExplicitLinerSetup& ExplicitLiner::setup() const {
  return state_->setup;
}
std::uint64_t ExplicitLiner::dof_count() const {
  return state_->setup.dof_count();
}
std::uint64_t ExplicitLiner::cell_count() const {
  return state_->setup.cell_count;
}

double ExplicitLiner::critical_time_step(double contact_stiffness, double contact_damping) const {
  const State& s = *state_;
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t n = 0; n < s.setup.node_count; ++n)
    if (s.setup.mass[n] > 0.0)
      least = std::min(least,
                       central_difference_critical_step(
                           s.oscillator(n, contact_stiffness, contact_damping), s.setup.mass[n]));
  return least;
}

namespace {

/// The contact surface's mass scaling (explicit_step_rules.h) of the liner's nodes.
SurfaceMassDeficit mass_deficit(const ExplicitLiner::State& s,
                                double dt,
                                double contact_stiffness,
                                double contact_damping) {
  return surface_mass_deficit(
      s.setup.node_count, dt / s.setup.options.time_step_safety, [&](std::size_t n) {
        return ScaledNode{s.setup.mass[n], s.setup.surface_vertex_of_node[n] >= 0,
                          s.oscillator(n, contact_stiffness, contact_damping)};
      });
}

}  // namespace

double ExplicitLiner::contact_surface_mass_needed(double dt,
                                                  double contact_stiffness,
                                                  double contact_damping) const {
  const SurfaceMassDeficit d = mass_deficit(*state_, dt, contact_stiffness, contact_damping);
  return d.interior_unstable ? std::numeric_limits<double>::infinity() : d.deficit;
}

double ExplicitLiner::scale_contact_surface_mass(double dt,
                                                 double contact_stiffness,
                                                 double contact_damping) {
  check_inversion();
  State& s = *state_;
  if (s.started)
    throw std::logic_error("ExplicitLiner::scale_contact_surface_mass: only before the first step");
  const SurfaceMassDeficit d = mass_deficit(s, dt, contact_stiffness, contact_damping);
  if (d.interior_unstable)
    throw interior_time_step_error(dt, s.setup.options.time_step_safety * critical_time_step());
  for (const auto& [n, stable_mass] : d.raise)
    s.setup.mass[n] = stable_mass;
  s.added_mass += d.deficit;
  core_->set_masses(s.setup.mass);
  return d.deficit;
}

double ExplicitLiner::mass() const {
  double m = 0.0;
  for (double x : state_->setup.mass)
    m += x;
  return m;
}
double ExplicitLiner::added_mass() const {
  return state_->added_mass;
}

void ExplicitLiner::set_time_step(double dt, double contact_stiffness, double contact_damping) {
  check_inversion();
  State& s = *state_;
  const double stable =
      s.setup.options.time_step_safety * critical_time_step(contact_stiffness, contact_damping);
  check_time_step(dt, stable, s.setup.options, contact_stiffness, contact_damping);
  s.dt_previous = s.started ? s.dt : dt;
  s.dt = dt;
}

double ExplicitLiner::time_step() const {
  return state_->dt;
}
double ExplicitLiner::time() const {
  return state_->t;
}
std::uint64_t ExplicitLiner::step_count() const {
  return state_->steps;
}

void ExplicitLiner::set_frame(const FrameState& frame) {
  State& s = *state_;
  s.frame = frame;
  const double c = std::cos(frame.angle), sn = std::sin(frame.angle);
  const Vector3& g = frame.gravity;
  s.frame_gravity = {c * g[0] + sn * g[1], -sn * g[0] + c * g[1], g[2]};
}
const FrameState& ExplicitLiner::frame() const {
  return state_->frame;
}

void ExplicitLiner::set_surface_forces(const std::vector<double>& forces) {
  State& s = *state_;
  if (forces.size() != s.surface_forces.size())
    throw std::invalid_argument("set_surface_forces: " + std::to_string(s.surface_forces.size()) +
                                " values (3 per surface vertex) expected, got " +
                                std::to_string(forces.size()));
  s.surface_forces = forces;
  s.surface_forces_on_host = true;
  core_->set_surface_forces(forces);
}
const std::vector<double>& ExplicitLiner::surface_forces() const {
  const State& s = *state_;
  if (!s.surface_forces_on_host) {
    core_->download_surface_forces(s.surface_forces);
    s.surface_forces_on_host = true;
  }
  return s.surface_forces;
}
ExplicitLiner::SurfaceArrays ExplicitLiner::surface_arrays() {
  return core_->surface_arrays();
}
void ExplicitLiner::surface_forces_written() {
  state_->surface_forces_on_host = false;
  core_->scatter_surface_forces();
}

namespace {

void raise_if_inverted(
    const ExplicitLinerSetup& setup, long cell, int q, double t, std::uint64_t step) {
  if (cell >= 0)
    throw inverted_cell_error(setup.cell_center[std::size_t(cell)], q, t, step);
}

}  // namespace

/// The shell's step: the bolted face's forces at t_n (rubber, body, damping, external) load the
/// ring, which steps to t_n+1 and gives the driven nodes' displacements there to advance().
void ExplicitLiner::step_shell(const explicit_detail::StepTerms& terms) {
  State& s = *state_;
  const auto start = std::chrono::steady_clock::now();
  RingShell& ring = *s.shell;
  core_->driven_forces(terms, s.shell_forces);
  ring.set_loads(s.shell_forces, s.frame_gravity, s.frame.omega);
  const RingPowers powers = ring.step(s.dt);
  s.shell_work.body_force_work += terms.h * powers.body;
  s.shell_work.damping_dissipation += terms.h * powers.damping;
  s.shell_last_power = powers;
  const std::vector<double> at_end = ring.node_displacements();
  const std::size_t n = s.setup.driven_node.size();
  std::vector<double> target(3 * n, 0.0);
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t d = 0; d < 2; ++d)
      target[3 * j + d] = at_end[2 * j + d];
  core_->set_driven_displacements(target);
  s.shell_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

const RingShell* ExplicitLiner::shell() const {
  return state_->shell.get();
}
const std::vector<double>& ExplicitLiner::shell_interface_forces() const {
  return state_->shell_forces;
}
double ExplicitLiner::shell_seconds() const {
  return state_->shell_seconds;
}

void ExplicitLiner::check_inversion() const {
  State& s = *state_;
  if (s.unchecked_steps == 0)
    return;
  const Core::Inversion inv = core_->take_inversion();
  s.unchecked_steps = 0;
  if (inv.found) {
    // The steps after it changed nothing: the clock goes back to the step that inverted.
    const State::Clock& c = s.checked;
    const std::uint64_t done = inv.step - c.steps;
    s.steps = inv.step;
    s.t = inv.t;
    s.steps_since_start = c.steps_since_start + done;
    s.started = c.started || done > 0;
    s.dt_previous = done > 0 ? s.dt : c.dt_previous;
    ++s.revision;
    throw inverted_cell_error(
        inv.cell >= 0 ? s.setup.cell_center[std::size_t(inv.cell)] : Vector3{0, 0, 0}, inv.q, inv.t,
        inv.step);
  }
}

void ExplicitLiner::step() {
  State& s = *state_;
  if (!(s.dt > 0.0))
    throw std::logic_error("ExplicitLiner::step: set_time_step first");
  if (s.unchecked_steps == 0)
    s.checked = {s.t, s.dt_previous, s.steps, s.steps_since_start, s.started};
  core_->step_force(s.setup.options.rayleigh_beta, s.steps, s.t);
  ++s.unchecked_steps;
  // With a shell at once: its step reads the forces, which must not be an inverted state's.
  if (s.shell || s.unchecked_steps >= s.inversion_check_steps)
    check_inversion();
  explicit_detail::StepTerms terms;
  for (int d = 0; d < 3; ++d)
    terms.frame.gravity[d] = s.frame_gravity[std::size_t(d)];
  terms.frame.omega = s.frame.omega;
  terms.frame.omega_dot = s.frame.omega_dot;
  terms.dt = s.dt;
  // v^{n+1/2} = v^{n-1/2} + (dt_{n-1/2} + dt_{n+1/2}) / 2 a^n (a change of step keeps second
  // order); the first step advances v by dt/2.
  terms.h = s.started ? 0.5 * (s.dt_previous + s.dt) : 0.5 * s.dt;
  terms.alpha = s.setup.options.rayleigh_alpha;
  terms.started = s.started;
  if (s.shell)
    step_shell(terms);
  // The work counters now run to t_n + dt/2; energies() reports t_n and takes the half step back.
  core_->advance(terms);
  s.dt_previous = s.dt;
  ++s.steps_since_start;
  s.started = true;
  s.t += s.dt;
  ++s.steps;
  ++s.revision;
}

void ExplicitLiner::set_inversion_check_steps(std::uint64_t steps) {
  if (steps < 1)
    throw std::invalid_argument("ExplicitLiner::set_inversion_check_steps: at least 1 step");
  check_inversion();
  state_->inversion_check_steps = steps;
}

std::uint64_t ExplicitLiner::state_revision() const {
  return state_->revision;
}

const ContactSurface& ExplicitLiner::contact_surface() const {
  return state_->setup.surface;
}
std::vector<double> ExplicitLiner::surface_positions() const {
  check_inversion();
  return core_->surface_values(true);
}
std::vector<double> ExplicitLiner::surface_velocities() const {
  check_inversion();
  return core_->surface_values(false);
}
std::vector<double> ExplicitLiner::displacements() const {
  check_inversion();
  std::vector<double> u;
  core_->download(Core::Field::u, u);
  return u;
}
std::vector<ExplicitLiner::CellStressValues> ExplicitLiner::cell_stresses() const {
  check_inversion();
  std::vector<CellStressValues> values;
  core_->cell_stresses(values);
  return values;
}
std::vector<double> ExplicitLiner::velocities() const {
  check_inversion();
  std::vector<double> v;
  core_->download(Core::Field::v, v);
  return v;
}

namespace {

/// A nodal field of the reference position, zero in held components, a follower taking its
/// leader's value.
std::vector<double> nodal_field(const ExplicitLinerSetup& s,
                                const std::function<Vector3(const Vector3&)>& field) {
  std::vector<double> values(3 * s.node_count, 0.0);
  for (std::size_t n = 0; n < s.node_count; ++n) {
    const std::size_t from = s.leader[n] >= 0 ? std::size_t(s.leader[n]) : n;
    const Vector3 val = field(s.reference_position[from]);
    for (unsigned d = 0; d < 3; ++d)
      values[3 * n + d] = ((s.held[n] >> d) & 1u) || s.driven_index[n] >= 0 ? 0.0 : val[d];
  }
  return values;
}

}  // namespace

void ExplicitLiner::set_displacement(const std::function<Vector3(const Vector3&)>& field) {
  check_inversion();
  State& s = *state_;
  core_->upload(Core::Field::u, nodal_field(s.setup, field));
  ++s.revision;
  // The state jumped: the work counters restart, from the strain energy of the new state (taken
  // when energies are next asked for, so that setting a bad state is not itself an error).
  core_->set_work_counters(Core::WorkCounters{});
  s.strain_reset_pending = true;
}

void ExplicitLiner::set_velocity(const std::function<Vector3(const Vector3&)>& field) {
  check_inversion();
  State& s = *state_;
  const std::vector<double> v = nodal_field(s.setup, field);
  core_->upload(Core::Field::v, v);
  core_->upload(Core::Field::v_previous, v);
  s.started = false;
  s.steps_since_start = 0;
  reset_work_counters();
}

std::vector<double> ExplicitLiner::internal_force() const {
  check_inversion();
  int q = -1;
  raise_if_inverted(state_->setup, core_->internal_force(0.0, &q), q, state_->t, state_->steps);
  std::vector<double> f;
  core_->download(Core::Field::f_int, f);
  return f;
}

void ExplicitLiner::evaluate_internal_force(unsigned repetitions) {
  check_inversion();
  for (unsigned r = 0; r < repetitions; ++r) {
    int q = -1;
    raise_if_inverted(state_->setup, core_->internal_force(0.0, &q), q, state_->t, state_->steps);
  }
}

namespace {

/// The work since the last reset (external, damping, body, internal: the rubber's share of the
/// strain) and the last step's powers, from the backend's counters.
void read_work(const ExplicitLiner::Core& core, EnergyReport& work, double last_power[4]) {
  const ExplicitLiner::Core::WorkCounters c = core.work_counters();
  work = EnergyReport{};
  work.external_work = c[0];
  work.damping_dissipation = c[1];
  work.body_force_work = c[2];
  work.strain = c[3];
  for (int k = 0; k < 4; ++k)
    last_power[k] = c[std::size_t(4 + k)];
}

/// The strain energy of u - back v; an InvertedElementError naming the cell where one inverts.
double checked_strain_energy(const ExplicitLiner::Core& core,
                             const ExplicitLinerSetup& setup,
                             double back,
                             double t,
                             std::uint64_t step) {
  long cell = -1;
  const double e = core.strain_energy(back, &cell);
  if (!std::isfinite(e))
    throw inverted_cell_error(cell >= 0 ? setup.cell_center[std::size_t(cell)] : Vector3{0, 0, 0},
                              -1, t, step);
  return e;
}

}  // namespace

EnergyReport ExplicitLiner::energies() const {
  check_inversion();
  const State& s = *state_;
  if (s.strain_reset_pending) {
    s.strain_reset_pending = false;
    s.strain_at_reset = checked_strain_energy(*core_, s.setup, 0.0, s.t, s.steps);
  }
  // After a step the state holds u^{n+1} and v^{n+1/2}; the energies are those of step n, with
  // u^n = u^{n+1} - dt v^{n+1/2} and v^n the mean of the two half-step velocities (right after
  // the first step, v^0 itself), so that the kinetic and the strain energy belong to one instant.
  const double strain =
      checked_strain_energy(*core_, s.setup, s.started ? s.dt : 0.0, s.t, s.steps);
  const double kinetic = core_->kinetic_energy(!s.started ? 0 : s.steps_since_start == 1 ? 1 : 2);
  EnergyReport work;
  double last_power[4];
  read_work(*core_, work, last_power);
  EnergyReport e = energies_at_step(work, last_power, s.started ? 0.5 * s.dt : 0.0, strain,
                                    s.strain_at_reset, kinetic);
  if (s.shell) {
    const RingEnergies ring = s.shell->energies();
    const double back = s.started ? 0.5 * s.dt : 0.0;
    e.kinetic += ring.kinetic;
    e.strain += ring.strain;
    e.body_force_work += s.shell_work.body_force_work - back * s.shell_last_power.body;
    e.damping_dissipation += s.shell_work.damping_dissipation - back * s.shell_last_power.damping;
  }
  return e;
}

ExplicitLinerState ExplicitLiner::save_state() const {
  check_inversion();
  const State& s = *state_;
  ExplicitLinerState out;
  out.dt = s.dt;
  out.dt_previous = s.dt_previous;
  out.t = s.t;
  out.steps = s.steps;
  out.revision = s.revision;
  out.steps_since_start = s.steps_since_start;
  out.started = s.started;
  out.frame = s.frame;
  read_work(*core_, out.work, out.last_power.data());
  out.added_mass = s.added_mass;
  out.strain_at_reset = s.strain_at_reset;
  out.strain_reset_pending = s.strain_reset_pending;
  core_->download(Core::Field::u, out.u);
  core_->download(Core::Field::v, out.v);
  core_->download(Core::Field::v_previous, out.v_previous);
  core_->download(Core::Field::f_int, out.f_int);
  out.surface_forces = surface_forces();
  if (s.shell) {
    out.shell = s.shell->state();
    out.shell_forces = s.shell_forces;
    out.shell_work = s.shell_work;
    out.shell_last_power = s.shell_last_power;
  }
  return out;
}

void ExplicitLiner::restore_state(const ExplicitLinerState& in) {
  // A verdict not yet read belongs to the state this one replaces.
  core_->take_inversion();
  state_->unchecked_steps = 0;
  State& s = *state_;
  auto refuse = [](const std::string& what) {
    throw std::invalid_argument("ExplicitLiner::restore_state: " + what);
  };
  const std::size_t dofs = 3 * s.setup.node_count;
  for (const std::vector<double>* field : {&in.u, &in.v, &in.v_previous, &in.f_int})
    if (field->size() != dofs)
      refuse("a state of " + std::to_string(field->size()) + " values per field for a liner of " +
             std::to_string(dofs) + " DoFs (another mesh)");
  if (in.surface_forces.size() != s.surface_forces.size())
    refuse("another contact surface (" + std::to_string(in.surface_forces.size() / 3) +
           " vertices for " + std::to_string(s.surface_forces.size() / 3) + ")");
  if (in.dt != s.dt)
    refuse("a state stepped at " + std::to_string(in.dt) + " s for a liner set to " +
           std::to_string(s.dt) + " s");
  if (in.added_mass != s.added_mass)
    refuse("a state with " + std::to_string(in.added_mass) + " kg added to the surface for " +
           std::to_string(s.added_mass) + " kg");
  if (in.shell.empty() != !s.shell)
    refuse(s.shell ? "a state without a shell for a liner with one"
                   : "a state with a shell for a liner without one");
  if (s.shell)
    s.shell->set_state(in.shell);  // throws for another ring
  s.dt_previous = in.dt_previous;
  s.t = in.t;
  s.steps = in.steps;
  s.revision = std::max(s.revision, in.revision) + 1;  // newer than any reader's copy of u
  s.steps_since_start = in.steps_since_start;
  s.started = in.started;
  set_frame(in.frame);
  core_->set_work_counters({in.work.external_work, in.work.damping_dissipation,
                            in.work.body_force_work, in.work.strain, in.last_power[0],
                            in.last_power[1], in.last_power[2], in.last_power[3]});
  s.strain_at_reset = in.strain_at_reset;
  s.strain_reset_pending = in.strain_reset_pending;
  core_->upload(Core::Field::u, in.u);
  core_->upload(Core::Field::v, in.v);
  core_->upload(Core::Field::v_previous, in.v_previous);
  core_->upload(Core::Field::f_int, in.f_int);
  set_surface_forces(in.surface_forces);
  s.shell_forces = in.shell_forces;
  s.shell_work = in.shell_work;
  s.shell_last_power = in.shell_last_power;
}

void ExplicitLiner::reset_work_counters() {
  check_inversion();
  State& s = *state_;
  core_->set_work_counters(Core::WorkCounters{});
  s.shell_work = EnergyReport{};
  s.shell_last_power = RingPowers{};
  s.strain_reset_pending = false;
  s.strain_at_reset = checked_strain_energy(*core_, s.setup, s.started ? s.dt : 0.0, s.t, s.steps);
}

}  // namespace tumbler::structure
