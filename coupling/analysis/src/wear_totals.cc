#include "tumbler/coupling/analysis/wear_totals.h"

#include <utility>

namespace tumbler::coupling::analysis {

WearTotals::WearTotals(SurfaceTriangleMap triangles, const cases::WearOptions& options)
    : triangles_(std::move(triangles)), options_(options) {
  restart();
}

void WearTotals::add(const charge::WallWear& wear) {
  const std::size_t nt = triangle_count();
  for (const charge::WallWearField& f : charge::wall_wear_fields) {
    std::vector<double>& total = totals_.*f.member;
    const std::vector<double>& part = wear.*f.member;
    for (std::size_t t = 0; t < nt && t < part.size(); ++t)
      total[t] += part[t];
  }
}

void WearTotals::restart() {
  for (const charge::WallWearField& f : charge::wall_wear_fields)
    (totals_.*f.member).assign(triangle_count(), 0.0);
}

double WearTotals::archard_volume(std::size_t t) const {
  return options_.archard_specific_wear_rate * totals_.sliding_load[t];
}

double WearTotals::behind_face_contact_steps() const {
  double sum = 0;
  for (double x : totals_.behind_face_steps)
    sum += x;
  return sum;
}

}  // namespace tumbler::coupling::analysis
