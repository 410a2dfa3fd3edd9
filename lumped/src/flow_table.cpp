#include "microcomp/lumped/flow_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"
#include "microcomp/physics/radial_gap.hpp"

namespace microcomp::lumped {
namespace {

/// The quadratic loss law dp = alpha Q + beta Q^2 through two points of a row
/// (R = dp/Q linear in Q between them).
struct SegmentLaw {
  double alpha = 0.0;  // Pa s/m^3
  double beta = 0.0;   // Pa s^2/m^6
  /// d(dp)/dQ, > 0 where the law can be solved uniquely for Q.
  double slope(double q) const { return alpha + 2.0 * beta * q; }
};

SegmentLaw segment_law(const FlowTableRow& row, std::size_t j) {
  const double q0 = row.volume_flow[j], q1 = row.volume_flow[j + 1];
  const double r0 = row.pressure_drop[j] / q0, r1 = row.pressure_drop[j + 1] / q1;
  const double beta = (r1 - r0) / (q1 - q0);
  return {r0 - beta * q0, beta};
}

/// Q of one row at drop dp (the table's gas): the law of the segment dp falls
/// in, or of the end segment outside the row.
double row_flow(const FlowTableRow& row, double dp) {
  const auto& drops = row.pressure_drop;
  const auto above = std::upper_bound(drops.begin(), drops.end(), dp);
  const std::size_t last_segment = drops.size() - 2;
  const std::size_t j =
      above == drops.begin() ? 0 : std::min(std::size_t(above - drops.begin()) - 1, last_segment);
  const SegmentLaw law = segment_law(row, j);
  return physics::quadratic_loss_flow(law.alpha, law.beta, dp);
}

/// The segment of a row that holds flow q (the end segments continue outside).
std::size_t segment_of_flow(const FlowTableRow& row, double q) {
  const auto& flows = row.volume_flow;
  const auto above = std::upper_bound(flows.begin(), flows.end(), q);
  if (above == flows.begin()) return 0;
  return std::min(std::size_t(above - flows.begin()) - 1, flows.size() - 2);
}

/// Q between two heights: the scaled resistance f = R h^3 = dp h^3 / Q,
/// linear in Q along each row (its segment laws), is interpolated linearly in h
/// at fixed Q (fixed gap and hole Reynolds numbers, which go as Q alone). For
/// constant xi1, xi2, f = xi1 A + xi2 B Q h is linear in h: exact. Then
/// dp h^3 = Q f(h, Q) is solved for Q on the piece between the rows' breakpoints
/// where it falls (a quadratic there; increasing, as each row's is).
double interpolated_flow(const FlowTableRow& lo, const FlowTableRow& hi, double w, double gap,
                         double dp) {
  std::vector<double> breaks;
  for (const FlowTableRow* row : {&lo, &hi})
    breaks.insert(breaks.end(), row->volume_flow.begin() + 1, row->volume_flow.end() - 1);
  std::sort(breaks.begin(), breaks.end());
  const double lo3 = lo.gap * lo.gap * lo.gap, hi3 = hi.gap * hi.gap * hi.gap;
  // f = c0 + c1 Q on the piece holding q
  const auto scaled_law = [&](double q) {
    const SegmentLaw a = segment_law(lo, segment_of_flow(lo, q));
    const SegmentLaw b = segment_law(hi, segment_of_flow(hi, q));
    return SegmentLaw{(1.0 - w) * lo3 * a.alpha + w * hi3 * b.alpha,
                      (1.0 - w) * lo3 * a.beta + w * hi3 * b.beta};
  };
  const double target = dp * gap * gap * gap;
  std::size_t piece = 0;
  while (piece < breaks.size()) {
    const SegmentLaw f = scaled_law(breaks[piece]);
    if (breaks[piece] * (f.alpha + f.beta * breaks[piece]) >= target) break;
    ++piece;
  }
  const double inside = breaks.empty()           ? lo.volume_flow.front()
                        : piece == 0             ? 0.5 * breaks.front()
                        : piece == breaks.size() ? 2.0 * breaks.back()
                                                 : 0.5 * (breaks[piece - 1] + breaks[piece]);
  const SegmentLaw f = scaled_law(inside);
  return physics::quadratic_loss_flow(f.alpha, f.beta, target);
}

void validate_row(const FlowTableRow& row, const std::string& f) {
  MICROCOMP_REQUIRE(std::isfinite(row.gap) && row.gap > 0.0, f + ".gap",
                    "must be > 0 m, got " + format_number(row.gap));
  MICROCOMP_REQUIRE(row.pressure_drop.size() == row.volume_flow.size(), f + ".volume_flow",
                    "needs one flow per pressure drop");
  MICROCOMP_REQUIRE(row.pressure_drop.size() >= 2, f + ".pressure_drop",
                    "needs at least 2 points (a segment of the loss law), got " +
                        std::to_string(row.pressure_drop.size()));
  for (std::size_t j = 0; j < row.pressure_drop.size(); ++j) {
    const std::string at = "[" + std::to_string(j) + "]";
    const double dp = row.pressure_drop[j], q = row.volume_flow[j];
    MICROCOMP_REQUIRE(std::isfinite(dp) && dp > 0.0 && (j == 0 || dp > row.pressure_drop[j - 1]),
                      f + ".pressure_drop" + at,
                      "must be > 0 Pa and increase point by point, got " + format_number(dp));
    MICROCOMP_REQUIRE(std::isfinite(q) && q > 0.0 && (j == 0 || q > row.volume_flow[j - 1]),
                      f + ".volume_flow" + at,
                      "must be > 0 m^3/s and increase with the drop, got " + format_number(q));
  }
  for (std::size_t j = 0; j + 1 < row.pressure_drop.size(); ++j) {
    const SegmentLaw law = segment_law(row, j);
    const std::string at = "[" + std::to_string(j + 1) + "]";
    MICROCOMP_REQUIRE(j > 0 || law.alpha > 0.0, f + ".volume_flow[1]",
                      "the first two points extrapolate to a viscous resistance <= 0 at dp -> 0 "
                      "(alpha = " +
                          format_number(law.alpha) + " Pa s/m^3)");
    MICROCOMP_REQUIRE(
        law.slope(row.volume_flow[j]) > 0.0 && law.slope(row.volume_flow[j + 1]) > 0.0,
        f + ".volume_flow" + at,
        "the loss law through this point and the one before is not monotonic "
        "between them (dp would not fix Q)");
  }
}

}  // namespace

void FlowTable::validate(const std::string& field) const {
  MICROCOMP_REQUIRE_POSITIVE(density, field + ".density", "kg/m^3");
  MICROCOMP_REQUIRE_POSITIVE(viscosity, field + ".viscosity", "Pa s");
  MICROCOMP_REQUIRE(rows.size() >= 2, field + ".rows",
                    "needs at least 2 gap heights, got " + std::to_string(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string f = field + ".rows[" + std::to_string(i) + "]";
    validate_row(rows[i], f);
    MICROCOMP_REQUIRE(i == 0 || rows[i].gap > rows[i - 1].gap, f + ".gap",
                      "gaps must increase, got " + format_number(rows[i].gap));
  }
}

double FlowTable::volume_flow(double gap, double pressure_drop, double rho, double mu) const {
  if (!(gap > 0.0) || !(pressure_drop > 0.0)) return 0.0;
  // Reynolds similarity: the drop and flow of the table's gas that match these.
  const double flow_scale = (mu * density) / (rho * viscosity);
  const double dp = pressure_drop * (rho / density) * (viscosity / mu) * (viscosity / mu);
  const FlowTableRow* end = gap <= rows.front().gap  ? &rows.front()
                            : gap >= rows.back().gap ? &rows.back()
                                                     : nullptr;
  if (end) {
    // The end height's loss factors held: f(h, Q) = f_e(Q h / h_e), so
    // Q' = Q h / h_e is the end row's flow at dp (h / h_e)^4.
    const double s = gap / end->gap;
    return flow_scale * row_flow(*end, dp * s * s * s * s) / s;
  }
  const auto above = std::upper_bound(rows.begin(), rows.end(), gap,
                                      [](double h, const FlowTableRow& r) { return h < r.gap; });
  const FlowTableRow &lo = *(above - 1), &hi = *above;
  return flow_scale * interpolated_flow(lo, hi, (gap - lo.gap) / (hi.gap - lo.gap), gap, dp);
}

}  // namespace microcomp::lumped
