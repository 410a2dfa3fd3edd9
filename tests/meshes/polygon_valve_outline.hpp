// Test helper: the union outline (plate disc + arms in one polygon) of a tethered
// valve with constant-width arms, built from arm_centerline and the widths alone,
// independently of the tethered mesher: each side line is the centreline offset by
// +-w/2, consecutive side lines meet at their intersection (miter), the first one
// starts where it leaves the rim circle r2 (the larger root of |p + t d| = r2), the
// last one ends on the anchor cap. Between the arms the rim is split into
// ceil(gap / step) equal chords with vertices on r2 (as the tethered builder does).
// Arms are taken in the valve's order, which must be counter-clockwise round the rim.
#pragma once

#include <cmath>
#include <vector>

#include "microcomp/meshes/planform.hpp"

namespace polygon_valve_test {

namespace mm = microcomp::meshes;

inline mm::PolygonValvePlanform union_outline(const mm::TetheredValvePlanform& v, double width,
                                              double step) {
  const double r2 = v.plate_radius, h = 0.5 * width;
  struct Side {
    std::vector<mm::Point2> right, left;
  };
  std::vector<Side> arms;
  for (int k = 0; k < static_cast<int>(v.arms.size()); ++k) {
    const std::vector<mm::Point2> c = mm::arm_centerline(v, k);
    const int ns = static_cast<int>(c.size()) - 1;
    std::vector<mm::Point2> d(ns), n(ns);
    for (int i = 0; i < ns; ++i) {
      const double dx = c[i + 1].x - c[i].x, dy = c[i + 1].y - c[i].y, l = std::hypot(dx, dy);
      d[i] = {dx / l, dy / l};
      n[i] = {-d[i].y, d[i].x};
    }
    Side side;
    for (double s : {-1.0, 1.0}) {
      std::vector<mm::Point2>& p = s < 0 ? side.right : side.left;
      auto offset = [&](int i) {
        return mm::Point2{c[i].x + s * h * n[i].x, c[i].y + s * h * n[i].y};
      };
      const mm::Point2 p0 = offset(0);
      const double b = p0.x * d[0].x + p0.y * d[0].y, q = p0.x * p0.x + p0.y * p0.y - r2 * r2;
      const double t0 = -b + std::sqrt(b * b - q);
      p.push_back({p0.x + t0 * d[0].x, p0.y + t0 * d[0].y});
      for (int i = 0; i + 1 < ns; ++i) {
        const mm::Point2 a = offset(i), e = offset(i + 1);
        const double den = d[i].x * d[i + 1].y - d[i].y * d[i + 1].x;
        if (std::abs(den) < 1e-12) continue;  // straight on: no vertex
        const double t = ((e.x - a.x) * d[i + 1].y - (e.y - a.y) * d[i + 1].x) / den;
        p.push_back({a.x + t * d[i].x, a.y + t * d[i].y});
      }
      p.push_back({c[ns].x + s * h * n[ns - 1].x, c[ns].y + s * h * n[ns - 1].y});
    }
    arms.push_back(side);
  }
  mm::PolygonValvePlanform out;
  out.plate_radius = r2;
  out.seat_hole_radius = v.seat_hole_radius;
  std::vector<mm::Point2>& ring = out.outline.outer;
  const double two_pi = 2.0 * std::acos(-1.0);
  for (std::size_t k = 0; k < arms.size(); ++k) {
    const Side& a = arms[k];
    ring.insert(ring.end(), a.right.begin(), a.right.end());
    out.anchored_edges.push_back(static_cast<int>(ring.size()) - 1);  // right end -> left end
    ring.insert(ring.end(), a.left.rbegin(), a.left.rend());
    // Free rim from this arm's left root to the next arm's right root.
    const mm::Point2 from = a.left.front(), to = arms[(k + 1) % arms.size()].right.front();
    const double a0 = std::atan2(from.y, from.x);
    double gap = std::fmod(std::atan2(to.y, to.x) - a0, two_pi);
    if (gap < 0.0) gap += two_pi;
    const int pieces = static_cast<int>(std::ceil(gap / step - 1e-9));
    for (int i = 1; i < pieces; ++i) {
      const double t = a0 + gap * i / pieces;
      ring.push_back({r2 * std::cos(t), r2 * std::sin(t)});
    }
  }
  return out;
}

/// The same valve with the outer ring reversed (clockwise) and the anchored edges
/// renumbered so that they name the same physical edges.
inline mm::PolygonValvePlanform reversed(mm::PolygonValvePlanform v) {
  const int n = static_cast<int>(v.outline.outer.size());
  std::vector<mm::Point2> r(v.outline.outer.rbegin(), v.outline.outer.rend());
  v.outline.outer = r;
  // Reversed vertex i is original n-1-i; original edge e (e -> e+1) is reversed
  // vertices n-1-e and n-2-e, i.e. reversed edge n-2-e (mod n).
  for (int& e : v.anchored_edges) e = ((n - 2 - e) % n + n) % n;
  return v;
}

}  // namespace polygon_valve_test
