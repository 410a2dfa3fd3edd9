// Theoretical pressure ratios of a multistage compressor at zero flow and zero
// leak: each stage compresses its trapped gas polytropically from the largest
// chamber volume to the smallest (Section 4.1.1).
#pragma once

#include <vector>

namespace microcomp::lumped {

/// Stroke and dead volume of one pump chamber.
struct ChamberVolumes {
  double stroke_volume = 0.0;  // m^3, V_s: swept by the diaphragm, peak to peak
  double dead_volume = 0.0;    // m^3, V_d: left when the diaphragm is fully in
};

/// Volume ratio eps = V_s / (V_s + V_d)   (Eq. 4-6).
double volume_ratio(const ChamberVolumes& chamber);

/// One stage's ratio P_out/P_in = ((V_s + V_d)/V_d)^n   (Eq. 4-1, 4-4).
/// @param chamber           V_s >= 0, V_d > 0
/// @param polytropic_index  n >= 1 (1 isothermal, 1.4 adiabatic air)
double stage_pressure_ratio(const ChamberVolumes& chamber, double polytropic_index);

/// Product of the stage ratios: stages in series, each stage's inlet is the
/// previous stage's outlet (Eq. 4-5, configuration A: no volume between stages).
double total_pressure_ratio(const std::vector<ChamberVolumes>& stages, double polytropic_index);

/// Configuration B: an interconnect chamber of volume V_I between stage j and
/// j+1 counts as dead volume of stage j (corrected Eq. 4-24, with the exponent n
/// on each factor). interconnect_volumes[j] sits after
/// stage j; it has stages.size() - 1 entries (zero means configuration A).
/// This assumes the plenum is part of stage j's chamber: it is compressed with
/// it every cycle, with no valve between them.
double total_pressure_ratio_with_interconnects(const std::vector<ChamberVolumes>& stages,
                                               const std::vector<double>& interconnect_volumes,
                                               double polytropic_index);

/// The per-stage factors of the configuration-B product, in stage order.
std::vector<double> stage_pressure_ratios_with_interconnects(
    const std::vector<ChamberVolumes>& stages, const std::vector<double>& interconnect_volumes,
    double polytropic_index);

}  // namespace microcomp::lumped
