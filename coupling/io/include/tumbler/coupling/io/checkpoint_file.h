#pragma once
/// @file checkpoint_file.h
/// A run's state between two exchanges in one HDF5 file: the case it was set up from, the charge's
/// whole state (charge_state.h), for a deformable liner the coupler's and the liner's
/// (LinerCouplerState), and for a slurry the pulp's (SlurryCouplerState). Restored into a charge solver and a coupler built from the same case, it
/// continues the run as if it had never stopped: the same bit for bit on the CPU.
///
/// The file is written as `path.partial` and renamed over `path` when complete, so an earlier
/// checkpoint at `path` stays whole until the new one replaces it, and a write cut short leaves
/// only the .partial file. Arrays of plain data (vectors, contact histories) are stored as the
/// program lays them out: a checkpoint resumes in a build of the same version and precision on
/// the same kind of processor, the full and the lean build alike.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tumbler/charge/charge_state.h"
#include "tumbler/coupling/exchange/liner_coupler.h"
#include "tumbler/coupling/exchange/slurry_coupler.h"
#include "tumbler/coupling/io/state_archive.h"

namespace tumbler::coupling::io {

/// A file the case names (cases::case_input_files), as it was when the run began.
struct CheckpointInputFile {
  std::string parameter, path;
  std::vector<char> bytes;
};

struct RunCheckpoint {
  std::string case_source;  ///< where the case was read from
  std::string case_text;    ///< the case file's text
  /// The files it names: a resume reads its mesh and walls from these copies, wherever it runs.
  std::vector<CheckpointInputFile> input_files;
  charge::ChargeState charge;
  std::optional<exchange::LinerCouplerState> coupler;  ///< with a deformable liner
  std::optional<exchange::SlurryCouplerState> slurry;  ///< with a slurry
};

/// Writes `c` to `path` (through path.partial), and what `run_state` shows its archive (the run's
/// own state and its samplers', under /run). Throws std::runtime_error naming the file.
void write_checkpoint(const std::string& path,
                      const RunCheckpoint& c,
                      const std::function<void(ArchiveOut&)>& run_state = {});

/// Reads a checkpoint. Throws std::runtime_error naming the file and what is wrong: not a
/// checkpoint, another format, version or precision, a missing or malformed part.
RunCheckpoint read_checkpoint(const std::string& path);
/// Reads back what write_checkpoint's `run_state` wrote, into the members `run_state` shows.
void read_run_state(const std::string& path, const std::function<void(ArchiveIn&)>& run_state);

}  // namespace tumbler::coupling::io
