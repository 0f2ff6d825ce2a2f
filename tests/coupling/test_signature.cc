// Lifter signatures: AngleBinnedSignal (per-revolution binning, statistics over the steady
// revolutions) and extract_signature_features (toe, shoulder, peaks, S1-S7) on synthetic
// signatures whose features are known: a smooth trapezoid entering the charge at the toe
// and leaving it at the shoulder, with three lifter-bar peaks 30 deg apart, plus Gaussian
// noise of 5% of the peak height. Angles in the sensor convention (meshes/angle_convention.h).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "synthetic_signature.h"
#include "tumbler/coupling/analysis/angle_binned_signal.h"
#include "tumbler/coupling/analysis/signature_features.h"
#include "tumbler/meshes/angle_convention.h"

namespace tumbler::coupling {
namespace {

using namespace analysis;
using test::SyntheticSignature;

using meshes::kPi;
using meshes::wrap_degrees;

/// |a - b| the short way round the circle.
double angular_error(double a, double b) {
  return std::abs(wrap_degrees(a - b + 180.0) - 180.0);
}

/// Forward arc from a to b, in [0, 360).
double forward_arc(double a, double b) {
  return wrap_degrees(b - a);
}

bool within_arc(double angle, double start, double end) {
  return forward_arc(start, angle) <= forward_arc(start, end) + 1e-9;
}

// ---------------------------------------------------------------------------------------
// AngleBinnedSignal

TEST(AngleBinnedSignal, BinsTileTheCircle) {
  const AngleBinnedSignal one_degree;
  EXPECT_EQ(one_degree.bin_count(), 360u);
  const std::vector<double> c1 = one_degree.bin_centres_deg();
  EXPECT_DOUBLE_EQ(c1.front(), 0.5);
  EXPECT_DOUBLE_EQ(c1.back(), 359.5);

  const AngleBinnedSignal two_degrees(2.0);
  EXPECT_EQ(two_degrees.bin_count(), 180u);
  EXPECT_DOUBLE_EQ(two_degrees.bin_centres_deg()[1], 3.0);

  EXPECT_THROW(AngleBinnedSignal(0.0), std::invalid_argument);
  EXPECT_THROW(AngleBinnedSignal(-1.0), std::invalid_argument);
  EXPECT_THROW(AngleBinnedSignal(0.7), std::invalid_argument);  // 360 / 0.7 is not whole
}

TEST(AngleBinnedSignal, StatisticsAreOverPerRevolutionMeans) {
  AngleBinnedSignal signal;
  signal.add(10.2, 100.0);        // revolution 0, the start-up one
  signal.add(360.0 + 10.3, 1.0);  // revolution 1: two samples, mean 2
  signal.add(360.0 + 10.7, 3.0);
  signal.add(720.0 + 10.5, 4.0);  // revolution 2: one sample
  signal.add(720.0 + 200.0, 7.0);

  EXPECT_EQ(signal.revolutions_seen(), 3);
  EXPECT_EQ(signal.first_revolution_seen(), 0);

  const AngleProfile steady = signal.profile(signal.first_revolution_seen() + 1);
  EXPECT_EQ(steady.revolutions_used, 2);
  EXPECT_DOUBLE_EQ(steady.angle_deg[10], 10.5);
  EXPECT_DOUBLE_EQ(steady.mean[10], 3.0);    // (2 + 4) / 2: each revolution counts once
  EXPECT_DOUBLE_EQ(steady.spread[10], 1.0);  // population std of {2, 4}
  EXPECT_DOUBLE_EQ(steady.min[10], 2.0);
  EXPECT_DOUBLE_EQ(steady.max[10], 4.0);
  EXPECT_EQ(steady.revolutions[10], 2);
  EXPECT_DOUBLE_EQ(steady.mean[200], 7.0);
  EXPECT_DOUBLE_EQ(steady.spread[200], 0.0);  // one revolution: no spread
  EXPECT_EQ(steady.revolutions[200], 1);

  const AngleProfile all = signal.profile(0);
  EXPECT_EQ(all.revolutions_used, 3);
  EXPECT_DOUBLE_EQ(all.mean[10], (100.0 + 2.0 + 4.0) / 3.0);
  EXPECT_DOUBLE_EQ(all.max[10], 100.0);

  EXPECT_EQ(signal.profile(3).revolutions_used, 0);
  EXPECT_TRUE(std::isnan(signal.profile(3).mean[10]));
}

TEST(AngleBinnedSignal, EmptyBinsAreNaN) {
  AngleBinnedSignal signal;
  signal.add(360.0 + 45.5, 2.0);
  const AngleProfile p = signal.profile(1);
  EXPECT_DOUBLE_EQ(p.mean[45], 2.0);
  for (std::size_t i : {std::size_t(0), std::size_t(44), std::size_t(46), std::size_t(359)}) {
    EXPECT_TRUE(std::isnan(p.mean[i])) << i;
    EXPECT_TRUE(std::isnan(p.spread[i])) << i;
    EXPECT_TRUE(std::isnan(p.min[i])) << i;
    EXPECT_TRUE(std::isnan(p.max[i])) << i;
    EXPECT_EQ(p.revolutions[i], 0) << i;
  }
  const std::vector<double> unseen = signal.revolution_means(5);
  ASSERT_EQ(unseen.size(), 360u);
  EXPECT_TRUE(std::isnan(unseen[45]));
}

TEST(AngleBinnedSignal, WrapsAt360) {
  AngleBinnedSignal signal;
  signal.add(359.9, 1.0);          // revolution 0, last bin
  signal.add(360.0, 2.0);          // revolution 1, first bin
  signal.add(719.99, 3.0);         // revolution 1, last bin
  signal.add(-0.5, 4.0);           // revolution -1, last bin
  signal.add(std::nan(""), 9.0);   // ignored
  signal.add(10.0, std::nan(""));  // ignored

  EXPECT_EQ(signal.revolutions_seen(), 3);
  EXPECT_EQ(signal.first_revolution_seen(), -1);
  const std::vector<double> r0 = signal.revolution_means(0);
  EXPECT_DOUBLE_EQ(r0[359], 1.0);
  EXPECT_TRUE(std::isnan(r0[0]));
  EXPECT_TRUE(std::isnan(r0[10]));
  const std::vector<double> r1 = signal.revolution_means(1);
  EXPECT_DOUBLE_EQ(r1[0], 2.0);
  EXPECT_DOUBLE_EQ(r1[359], 3.0);
  EXPECT_DOUBLE_EQ(signal.revolution_means(-1)[359], 4.0);
}

// ---------------------------------------------------------------------------------------
// Synthetic signatures

struct BinnedSignal {
  std::vector<double> angle_deg, value;
};

/// The signature on `bins` uniform bins with Gaussian noise of `noise` (absolute).
BinnedSignal sample(const SyntheticSignature& sig, double noise, unsigned seed, int bins = 360) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  BinnedSignal b;
  for (int i = 0; i < bins; ++i) {
    const double a = (i + 0.5) * 360.0 / bins;
    b.angle_deg.push_back(a);
    b.value.push_back(sig.value_at(a) + noise * gauss(rng));
  }
  return b;
}

/// Largest errors over a set of extractions, printed for the record.
struct ErrorSummary {
  double toe = 0, shoulder = 0, largest_peak = 0, spacing = 0, peaks = 0;
  void print(const char* what) const {
    std::printf(
        "[ errors   ] %s: toe %.2f, shoulder %.2f, largest peak %.2f, spacing %.2f, "
        "any peak %.2f deg\n",
        what, toe, shoulder, largest_peak, spacing, peaks);
  }
};

/// Checks the features against the synthetic signature's and records the errors.
void expect_features_of(const SyntheticSignature& sig,
                        const SignatureFeatures& f,
                        ErrorSummary& errors) {
  ASSERT_TRUE(f.found) << f.message;
  const double toe = angular_error(f.toe_deg, sig.toe_deg);
  const double shoulder = angular_error(f.shoulder_deg, sig.shoulder_deg);
  const double largest = angular_error(f.largest_peak_deg, sig.peaks.front().first);
  const double spacing = std::abs(f.peak_spacing_deg - 30.0);
  EXPECT_LE(toe, 2.0) << f.toe_deg;
  EXPECT_LE(shoulder, 2.0) << f.shoulder_deg;
  EXPECT_LE(largest, 3.0) << f.largest_peak_deg;
  EXPECT_LE(spacing, 3.0) << f.peak_spacing_deg;
  ASSERT_EQ(f.peak_deg.size(), sig.peaks.size());
  for (std::size_t i = 0; i < sig.peaks.size(); ++i) {
    const double e = angular_error(f.peak_deg[i], sig.peaks[i].first);
    // The smallest peak is broad and low (curvature 0.007/deg^2): its position scatters by
    // about 1 deg at 5% noise, so it gets a wider band than the largest one.
    EXPECT_LE(e, 5.0) << "peak " << i << " at " << f.peak_deg[i];
    errors.peaks = std::max(errors.peaks, e);
  }
  EXPECT_NEAR(f.largest_peak_height, sig.peak_height(), 0.1 * sig.peak_height());
  EXPECT_NEAR(f.baseline, sig.baseline, 0.05 * sig.peak_height());
  errors.toe = std::max(errors.toe, toe);
  errors.shoulder = std::max(errors.shoulder, shoulder);
  errors.largest_peak = std::max(errors.largest_peak, largest);
  errors.spacing = std::max(errors.spacing, spacing);
}

/// S1..S7 are contiguous, cover the circle once and sit where the features say.
void expect_segmentation_of(const SignatureFeatures& f) {
  ASSERT_TRUE(f.found) << f.message;
  double covered = 0.0;
  for (std::size_t k = 0; k < 7; ++k) {
    EXPECT_NEAR(angular_error(f.segment_end_deg[k], f.segment_start_deg[(k + 1) % 7]), 0.0, 1e-9)
        << "S" << k + 1;
    covered += forward_arc(f.segment_start_deg[k], f.segment_end_deg[k]);
  }
  EXPECT_NEAR(covered, 360.0, 1e-6);
  EXPECT_NEAR(angular_error(f.segment_end_deg[1], f.toe_deg), 0.0, 1e-9);     // S2 ends at the toe
  EXPECT_GT(forward_arc(f.segment_start_deg[1], f.segment_end_deg[1]), 0.0);  // rising edge
  EXPECT_LT(forward_arc(f.segment_start_deg[1], f.segment_end_deg[1]), 20.0);
  EXPECT_TRUE(within_arc(f.largest_peak_deg, f.segment_start_deg[3], f.segment_end_deg[3]));
  EXPECT_TRUE(within_arc(f.shoulder_deg, f.segment_start_deg[5], f.segment_end_deg[5]));
  EXPECT_NEAR(angular_error(f.segment_start_deg[5], f.peak_deg.back()), 0.0, 1e-9);
  // The air arc is split in halves between S7 and S1.
  EXPECT_NEAR(forward_arc(f.segment_start_deg[6], f.segment_end_deg[6]),
              forward_arc(f.segment_start_deg[0], f.segment_end_deg[0]), 1e-6);
}

void expect_found_over_seeds(const SyntheticSignature& sig, const char* what) {
  ErrorSummary errors;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const BinnedSignal b = sample(sig, 0.05 * sig.peak_height(), seed);
    const SignatureFeatures f = extract_signature_features(b.angle_deg, b.value);
    expect_features_of(sig, f, errors);
    expect_segmentation_of(f);
    EXPECT_NEAR(f.noise, 0.05 * sig.peak_height(), 0.01 * sig.peak_height());
  }
  errors.print(what);
}

TEST(SignatureFeatures, NoisySignatureOverSeeds) {
  expect_found_over_seeds(SyntheticSignature{}, "toe 65, shoulder 195, 5% noise, 20 seeds");
}

TEST(SignatureFeatures, ShiftedSignatureOverSeeds) {
  SyntheticSignature shifted;  // the pilot mill's measured toe and shoulder
  shifted.toe_deg = 69.0;
  shifted.shoulder_deg = 202.0;
  shifted.peaks = {{100.0, 0.55}, {130.0, 0.35}, {160.0, 0.25}};
  expect_found_over_seeds(shifted, "toe 69, shoulder 202, peaks from 100, 5% noise, 20 seeds");
}

TEST(SignatureFeatures, SignatureWrappingThroughZero) {
  // Toe at 315, peaks at 355, 25 and 55, shoulder at 85: the passage crosses 0/360.
  const SyntheticSignature wrapped = SyntheticSignature{}.rotated(250.0);
  expect_found_over_seeds(wrapped, "rotated by 250 deg (through 0/360), 5% noise, 20 seeds");
}

TEST(SignatureFeatures, NoiseFreeSignature) {
  const SyntheticSignature sig;
  const BinnedSignal b = sample(sig, 0.0, 1);
  const SignatureFeatures f = extract_signature_features(b.angle_deg, b.value);
  ErrorSummary errors;
  expect_features_of(sig, f, errors);
  expect_segmentation_of(f);
  EXPECT_LE(errors.largest_peak, 0.5);
  EXPECT_LE(errors.spacing, 0.5);
  errors.print("noise-free");
}

TEST(SignatureFeatures, CoarserBinsAndGaps) {
  const SyntheticSignature sig;
  ErrorSummary errors;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    // 2 deg bins of the same sampled signal average twice the samples: 5% / sqrt(2) noise.
    BinnedSignal b = sample(sig, 0.05 / std::sqrt(2.0) * sig.peak_height(), seed, 180);
    for (std::size_t i = 0; i < b.value.size(); i += 7)
      b.value[i] = std::nan("");
    for (std::size_t i = 140; i < 150; ++i)
      b.value[i] = std::nan("");  // 20 deg in the air
    const SignatureFeatures f = extract_signature_features(b.angle_deg, b.value);
    expect_features_of(sig, f, errors);
    expect_segmentation_of(f);
  }
  errors.print("2 deg bins, every 7th bin and 20 deg missing, 3.5% noise, 10 seeds");
}

TEST(SignatureFeatures, NoiseOnlyIsNotFound) {
  const SyntheticSignature flat = [] {
    SyntheticSignature s;
    s.plateau = 0.0;
    s.peaks.clear();
    return s;
  }();
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const BinnedSignal b = sample(flat, 0.05, seed);
    const SignatureFeatures f = extract_signature_features(b.angle_deg, b.value);
    EXPECT_FALSE(f.found) << "seed " << seed << ": toe " << f.toe_deg;
    EXPECT_FALSE(f.message.empty());
    EXPECT_NEAR(f.baseline, 0.1, 0.02);
    EXPECT_NEAR(f.noise, 0.05, 0.01);
    EXPECT_TRUE(std::isnan(f.toe_deg));
  }
}

TEST(SignatureFeatures, SpikeIsNotAPassage) {
  SyntheticSignature flat;
  flat.plateau = 0.0;
  flat.peaks.clear();
  BinnedSignal b = sample(flat, 0.05, 3);
  for (int i = 100; i < 104; ++i)
    b.value[i] += 2.0;
  const SignatureFeatures f = extract_signature_features(b.angle_deg, b.value);
  EXPECT_FALSE(f.found);
  EXPECT_NE(f.message.find("spike"), std::string::npos) << f.message;
}

TEST(SignatureFeatures, AllNaNAndConstantAreNotFound) {
  const std::vector<double> angles = AngleBinnedSignal().bin_centres_deg();
  const SignatureFeatures none = extract_signature_features(
      angles, std::vector<double>(360, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(none.found);
  EXPECT_FALSE(none.message.empty());
  const SignatureFeatures constant =
      extract_signature_features(angles, std::vector<double>(360, 2.0));
  EXPECT_FALSE(constant.found);
  EXPECT_FALSE(constant.message.empty());
}

TEST(SignatureFeatures, RejectsInputThatIsNotOneRevolutionOfUniformBins) {
  const std::vector<double> angles = AngleBinnedSignal().bin_centres_deg();
  EXPECT_THROW(extract_signature_features(angles, std::vector<double>(359, 0.0)),
               std::invalid_argument);
  std::vector<double> uneven = angles;
  uneven[10] += 0.5;
  EXPECT_THROW(extract_signature_features(uneven, std::vector<double>(360, 0.0)),
               std::invalid_argument);
  EXPECT_THROW(extract_signature_features({0, 1, 2}, {0, 1, 2}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// Both together, as a run uses them

// Passages that did not cover the circle give no features, and say how much they covered: a
// record of 7 one-degree bins (a run stopped just after full speed), and a passage from the
// toe that ends before the shoulder.
TEST(SignatureFeatures, PartialPassagesAreNotFoundWithTheirCoverage) {
  const SyntheticSignature sig;
  const BinnedSignal full = sample(sig, 0.05 * sig.peak_height(), 3);
  ASSERT_TRUE(extract_signature_features(full.angle_deg, full.value).found);
  BinnedSignal seven = full;
  for (std::size_t i = 0; i < seven.value.size(); ++i)
    if (i < 353)
      seven.value[i] = std::nan("");
  SignatureFeatures f = extract_signature_features(seven.angle_deg, seven.value);
  EXPECT_FALSE(f.found);
  EXPECT_NEAR(f.covered_fraction, 7.0 / 360.0, 1e-12);
  EXPECT_NE(f.message.find("cover 7 of the 360 bins"), std::string::npos) << f.message;
  EXPECT_TRUE(std::isnan(f.toe_deg));
  // Binned from the lifter's samples: from 40 deg to 150 deg, past the toe and the first peaks.
  AngleBinnedSignal signal;
  for (double a = 40; a < 150; a += 0.5)
    signal.add(a, sig.value_at(a));
  const AngleProfile p = signal.profile(signal.first_revolution_seen());
  f = extract_signature_features(p.angle_deg, p.mean);
  EXPECT_FALSE(f.found);
  EXPECT_NE(f.message.find("cover 110 of the 360 bins, with a gap of 250 deg"), std::string::npos)
      << f.message;
}

TEST(SignatureFeatures, FromBinnedRevolutionsSkippingStartUp) {
  const SyntheticSignature sig = SyntheticSignature{}.rotated(4.0);  // toe 69, shoulder 199
  std::mt19937 rng(7);
  std::normal_distribution<double> gauss(0.0, 0.05);
  std::uniform_real_distribution<double> jitter(0.0, 0.37);
  AngleBinnedSignal signal;
  // The lifter starts at 15 deg and turns 4.5 times, sampled every ~0.37 deg. The start-up
  // revolution reads a charge not yet in place: a much larger load from the toe on.
  const double start = 15.0;
  for (double a = start; a < start + 4.5 * 360.0; a += 0.2 + jitter(rng)) {
    const bool start_up = a < 360.0;
    const double v = sig.value_at(a) + gauss(rng);
    signal.add(a, start_up ? 3.0 * v : v);
  }
  ASSERT_EQ(signal.revolutions_seen(), 5);
  const AngleProfile p = signal.profile(signal.first_revolution_seen() + 1);
  EXPECT_EQ(p.revolutions_used, 4);
  const SignatureFeatures f = extract_signature_features(p.angle_deg, p.mean);
  ErrorSummary errors;
  expect_features_of(sig, f, errors);
  expect_segmentation_of(f);
  errors.print("binned from 4.5 revolutions, start-up skipped");
}

}  // namespace
}  // namespace tumbler::coupling
