#pragma once
/// @file triangle_contact.h
/// Sphere-triangle contact geometry and the face/edge/vertex rule that makes a wall of
/// many triangles act as one smooth surface.

#include "tumbler/charge/vec3.h"

namespace tumbler::charge {

/// Where on a triangle the closest point to a sphere's centre lies.
enum class TriangleFeature : int { face = 0, edge = 1, vertex = 2 };

/// Closest point of a triangle to a point.
struct TriangleClosestPoint {
  Vec3 point;               ///< closest point on the triangle
  real w0, w1, w2;          ///< its barycentric weights (sum 1, all >= 0)
  TriangleFeature feature;  ///< interior, an edge, or a vertex
};

/// Closest point on triangle (a, b, c) to p by Voronoi regions of the vertices, edges and
/// face (Ericson, Real-Time Collision Detection, 2005, sec. 5.1.5), with the region kept.
TUMBLER_HD_INLINE TriangleClosestPoint closest_point_on_triangle(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const real d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0)
    return {a, 1, 0, 0, TriangleFeature::vertex};
  const Vec3 bp = p - b;
  const real d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3)
    return {b, 0, 1, 0, TriangleFeature::vertex};
  const real vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const real v = d1 / (d1 - d3);
    return {a + v * ab, 1 - v, v, 0, TriangleFeature::edge};
  }
  const Vec3 cp = p - c;
  const real d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6)
    return {c, 0, 0, 1, TriangleFeature::vertex};
  const real vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const real w = d2 / (d2 - d6);
    return {a + w * ac, 1 - w, 0, w, TriangleFeature::edge};
  }
  const real va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const real w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), 0, 1 - w, w, TriangleFeature::edge};
  }
  const real denom = real(1) / (va + vb + vc);
  const real v = vb * denom, w = vc * denom;
  return {a + v * ab + w * ac, 1 - v - w, v, w, TriangleFeature::face};
}

/// A sphere's contact with one triangle, before the smooth-wall rule.
struct WallContact {
  int touching;   ///< 0: no contact
  Vec3 normal;    ///< unit, from the centre toward where the push comes from (-push direction)
  real distance;  ///< centre's distance in front of the surface; < 0 behind it
};

/// The two-sided rule (a sheet, or a one-sided wall's convex corner): the closest point pushes
/// the centre away from itself when it is closer than the radius.
TUMBLER_HD_INLINE WallContact two_sided_contact(Vec3 centre,
                                                real radius,
                                                const TriangleClosestPoint& closest) {
  const Vec3 r = closest.point - centre;
  const real d2 = norm2(r);
  if (d2 >= radius * radius || d2 == real(0))
    return {0, Vec3{0, 0, 0}, 0};
  const real d = std::sqrt(d2);
  return {1, (real(1) / d) * r, d};
}

/// A sphere against the face of a solid (a one-sided triangle, its normal n along (b - a) x (c - a)
/// pointing out of the solid). The two-sided rule takes the normal from the centre to the closest
/// point, so a centre that has crossed the surface (a small ball rammed into soft rubber) is pushed
/// on through; here the push is always out of the solid. With h the signed height of the centre
/// above the triangle's plane:
///  - over the face (the centre's projection inside the triangle), -r < h < r: normal -n,
///    overlap r - h (more than r behind the plane);
///  - off the face (the closest point on an edge or vertex) and in front of the plane: the
///    two-sided rule, a convex corner;
///  - off the face and behind the plane, closer than r: the closest point still pushes the centre
///    toward itself, overlap r plus the distance. That is the centre under the bottom of a valley
///    (a dent), whose projections fall off both faces of the valley; where the centre is over a
///    neighbouring face as well (under a convex corner), that face pushes and the smooth-wall rule
///    drops this candidate, its point lying in the face's plane.
/// Deeper than r is not a contact: the wall lists reach r plus the skin, and the far face of a
/// thin part must not catch a ball in front of its near face.
TUMBLER_HD_INLINE WallContact one_sided_contact(
    Vec3 centre, real radius, Vec3 a, Vec3 b, Vec3 c, const TriangleClosestPoint& closest) {
  const Vec3 n_raw = cross(b - a, c - a);
  const real n_len = std::sqrt(norm2(n_raw));
  if (!(n_len > real(0)))
    return {0, Vec3{0, 0, 0}, 0};  // degenerate triangle: no face to push from
  const Vec3 n = (real(1) / n_len) * n_raw;
  const real h = dot(centre - a, n);
  if (closest.feature == TriangleFeature::face) {
    if (h >= radius || h <= -radius)
      return {0, Vec3{0, 0, 0}, 0};
    return {1, real(-1) * n, h};
  }
  WallContact edge = two_sided_contact(centre, radius, closest);
  if (edge.touching && !(h > real(0))) {
    // Behind the plane: toward the closest point, at a negative distance.
    edge.normal = real(-1) * edge.normal;
    edge.distance = -edge.distance;
  }
  return edge;
}

/// A sphere-triangle contact candidate, before the smooth-wall rule is applied.
struct TriangleContactCandidate {
  TriangleClosestPoint closest;
  Vec3 normal;    ///< unit vector from the sphere's centre to the closest point
  real distance;  ///< centre to closest point
  int entry;      ///< index of the wall-list entry (triangle) it came from
  int accepted;   ///< set by select_smooth_wall_contacts
};

/// Chooses which candidate contacts of one sphere are real, so that a wall made of many
/// triangles pushes like one smooth surface:
///  1. Faces first, then edges, then vertices.
///  2. A candidate is dropped when its contact point coincides (within tol) with an
///     accepted one: two triangles sharing the edge or vertex that the sphere touches,
///     or a sphere exactly over a shared edge.
///  3. An edge or vertex candidate is dropped when its contact point lies on or behind
///     the plane of an accepted face contact, i.e. the sphere already rests on a face
///     that contains (or hides) that point: a ball over one triangle of a flat wall,
///     however small its neighbours are, and the concave corner between two faces.
///  4. An edge or vertex candidate is dropped when its normal is within
///     smooth_wall_max_bend of an accepted contact's: it pushes the sphere the same way from
///     (nearly) the same place, the same surface bent a little. Without it, on a deformed
///     liner (or a jittered or CAD mesh) the edge of a triangle that shares only a vertex with
///     the accepted face sits a hair in front of that face's plane and was counted as a second
///     contact: a 1e-6 m jitter of the pilot slice's wall raised its power by 18%.
/// What remains are the face contacts, the edges and vertices that stick out (convex
/// corners), each counted once.
/// cos of the largest angle between two contact normals that rule 4 still takes as one
/// surface (5 degrees: far above the bends of a deformed liner near a contact, far below any
/// corner a liner is built with).
constexpr double smooth_wall_max_bend_cos = 0.99619469809174553;

TUMBLER_HD_INLINE void select_smooth_wall_contacts(TriangleContactCandidate* c,
                                                   int count,
                                                   real tol) {
  for (int pass = 0; pass < 3; ++pass) {
    const TriangleFeature feature = static_cast<TriangleFeature>(pass);
    for (int a = 0; a < count; ++a) {
      if (c[a].closest.feature != feature)
        continue;
      int keep = 1;
      for (int b = 0; b < count && keep; ++b) {
        if (!c[b].accepted)
          continue;
        if (norm2(c[a].closest.point - c[b].closest.point) <= tol * tol)
          keep = 0;
        if (feature != TriangleFeature::face &&
            dot(c[a].normal, c[b].normal) >= real(smooth_wall_max_bend_cos))
          keep = 0;
        if (feature != TriangleFeature::face && c[b].closest.feature == TriangleFeature::face) {
          // Plane of the accepted face, oriented towards the sphere (its normal is -c[b].normal).
          const real height = dot(c[a].closest.point - c[b].closest.point, c[b].normal);
          if (height >= -tol)
            keep = 0;
        }
      }
      c[a].accepted = keep;
    }
  }
}

}  // namespace tumbler::charge
