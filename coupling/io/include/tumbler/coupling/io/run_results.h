#pragma once
/// @file run_results.h
/// The writing of a mill run's results into its HDF5 result file (the layout is documented in
/// docs/outputs.md): the case, the power record, collision spectra, the averaged charge field,
/// the energy ledger and, for a coupled run, the exchange, lifter sensors, liner stress and wear.

#include <string>
#include <vector>

#include "tumbler/charge/charge_solver.h"
#include "tumbler/coupling/analysis/charge_field_average.h"
#include "tumbler/coupling/analysis/energy_ledger.h"
#include "tumbler/coupling/analysis/lifter_sensors.h"
#include "tumbler/coupling/analysis/power_record.h"
#include "tumbler/coupling/analysis/shell_sensors.h"
#include "tumbler/coupling/analysis/slurry_distribution.h"
#include "tumbler/coupling/analysis/wear_totals.h"
#include "tumbler/coupling/case/case_parameters.h"
#include "tumbler/coupling/exchange/liner_coupler.h"
#include "tumbler/coupling/exchange/slurry_coupler.h"
#include "tumbler/coupling/io/result_file.h"

namespace tumbler::coupling::io {

/// Where a run ran: the charge's backend ("cpu" or "cuda"), its device and precision.
struct RunPlatform {
  std::string backend, device, precision;
};

/// /case attribute `status`: kRunIncomplete from the file's creation (what a killed run leaves),
/// kRunComplete once every result is written, or "stopped: <why>" for a run that stopped on an
/// error with everything recorded so far kept.
inline constexpr const char* kRunIncomplete =
    "incomplete: the run had not finished when this file was last written";
inline constexpr const char* kRunComplete = "complete";
void set_run_status(ResultFile& result, const std::string& status);

/// /case: the case text and what the run was (version, platform, step, particle count, liner);
/// status kRunIncomplete.
void write_case(ResultFile& result,
                const cases::Case& c,
                const std::string& version,
                const RunPlatform& platform,
                double time_step,
                std::size_t particles,
                bool deformable);
class SeriesStream;

/// The run's series, appended as it goes (series_stream.h: each call adds what is new):
/// /time_series and /power/revolution_mean ...
void stream_power(SeriesStream& out, const analysis::PowerRecord& power);
/// ... /energy per completed revolution ...
void stream_energy_ledger(SeriesStream& out, const analysis::EnergyLedger& ledger);
/// ... and the coupled run's sensor records and /liner_stress series (a revolution's maximum
/// once it closed; final: the last one too).
void stream_liner_records(SeriesStream& out, const analysis::LinerSensors& sensors, bool final);
/// The shell sensors' series: /sensors/shell_<k>/{time, angle_deg, revolution, shell_angle_deg,
/// acceleration_radial, acceleration_tangential, hoop_strain, bolt_load}.
void stream_shell_records(SeriesStream& out, const analysis::ShellSensors& sensors);

/// /power attributes (mean_net_power_W: the record's mean from the 2nd revolution on).
void write_power(ResultFile& result, double mean_net_power_W, const cases::MillCase& mill);
/// /spectra: per pair type (materials a <= b) the normal and shear collision energy spectra.
void write_spectra(ResultFile& result,
                   const charge::CollisionSpectrum& spectrum,
                   const std::vector<std::string>& material_names);
/// /charge_field: the averaged solid fraction and velocities on the polar grid, toe and shoulder.
void write_charge_field(ResultFile& result,
                        const analysis::ChargeFieldAverage& field,
                        const analysis::ChargeFieldAverage::ToeShoulder& toe_shoulder);
/// /energy attributes (its series: stream_energy_ledger).
void write_energy_ledger(ResultFile& result, const analysis::EnergyLedger& ledger);
/// /coupling and the exchange's wall times in /performance.
void write_exchange(ResultFile& result, const exchange::LinerCoupler& coupler, bool periodic);
/// The pulp (Slurry/Model = sph): /slurry with its setup as attributes and, at each power sample
/// after the fill, the mean torque of the pulp on the walls and the slice's power it takes.
void write_slurry(ResultFile& result, const exchange::SlurryCoupler& slurry);
/// /slurry/field: the pulp's averaged volume fraction and velocities on the charge's polar grid,
/// its toe and shoulder, and where it is (slurry_distribution.h).
void write_slurry_field(ResultFile& result,
                        const analysis::ChargeFieldAverage& field,
                        const analysis::ChargeFieldAverage::ToeShoulder& toe_shoulder,
                        const analysis::SlurryDistribution& distribution);

/// What a sensor record's header needs from the run: the mill's internal diameter, its speed
/// at full speed and when full speed began.
struct SensorSetting {
  double mill_diameter_m, speed_rpm, full_speed_time_s;
};
/// /sensors attributes: the setting and every sensor lifter's angle at shell angle 0 (and the
/// conventions). Written when the result file opens too, so that a run's .partial file, or a
/// stopped run's, is read as a result file is (`tumbler signal/compare --partial`).
void write_sensor_setting(ResultFile& result,
                          const analysis::LinerSensors& sensors,
                          const SensorSetting& setting);
/// /sensors: the setting (write_sensor_setting), by-angle statistics and signature features
/// (the records: stream_liner_records).
void write_sensors(ResultFile& result,
                   const analysis::LinerSensors& sensors,
                   double scale_to_full_length,
                   const SensorSetting& setting);
/// /shell: the ring's parameters, its support's foundation per harmonic and its lowest modes'
/// frequencies; each shell sensor's position (/sensors/shell_<k> attributes).
void write_shell(ResultFile& result,
                 const analysis::ShellSensors& sensors,
                 const structure::RingShell& ring,
                 const cases::LinerStructureCase& structure);
/// /liner_stress attributes: the nearest approach to inverting, the steady maxima, the probes'
/// positions (the series: stream_liner_records).
void write_liner_stress(ResultFile& result, const analysis::LinerSensors& sensors);
/// /wear: per contact-surface triangle over `steady_duration` [s] at full speed.
void write_wear(ResultFile& result, const analysis::WearTotals& wear, double steady_duration);

}  // namespace tumbler::coupling::io
