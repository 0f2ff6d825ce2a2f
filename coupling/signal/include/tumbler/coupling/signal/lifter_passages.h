#pragma once
/// @file lifter_passages.h
/// A coupled run's lifter deflection signature over every passage of every sensor lifter: with
/// all lifters instrumented (Sensors/Lifters = all), 12 passages a revolution in the pilot mill,
/// so a feature comes with its spread over passages rather than from one lifter's few.

#include "tumbler/coupling/analysis/lifter_sensors.h"
#include "tumbler/coupling/io/result_file.h"
#include "tumbler/coupling/signal/signal_compare.h"

namespace tumbler::coupling::signal {

/// Every sensor lifter's deflection [m] from `from_time` [s] on (full speed), binned per passage;
/// complete passages only, so the one in which full speed began (the start-up passage) is left
/// out, and the first complete one is the one LinerSensors::signature starts from.
PassageProfiles lifter_deflection_passages(const analysis::LinerSensors& sensors, double from_time);

/// Their features, load (-deflection) positive.
RecordFeatures lifter_passage_features(const analysis::LinerSensors& sensors, double from_time);

/// /sensors/passages: the features of the mean over every passage (toe_deg, shoulder_deg,
/// largest_peak_deg, peak_spacing_deg) and, per feature, its mean, spread (standard deviation)
/// and count over the passages where it was found (<feature>_mean, _spread, _count); passages,
/// lifters.
void write_passage_features(io::ResultFile& result, const RecordFeatures& f, std::size_t lifters);

}  // namespace tumbler::coupling::signal
