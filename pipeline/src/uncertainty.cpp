#include "microcomp/pipeline/uncertainty.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "microcomp/pipeline/output.hpp"
#include "microcomp/pipeline/plot.hpp"
#include "microcomp/pipeline/results.hpp"

namespace microcomp::pipeline {

double sample_quantile(std::vector<double> samples, double p) {
  if (samples.empty()) throw std::invalid_argument("sample_quantile: no samples");
  std::sort(samples.begin(), samples.end());
  const double k = std::clamp(p, 0.0, 1.0) * double(samples.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(k));
  const std::size_t hi = std::min(lo + 1, samples.size() - 1);
  return samples[lo] + (k - double(lo)) * (samples[hi] - samples[lo]);
}

SampleSummary summarize_samples(const OutputSamples& output) {
  const std::vector<double>& samples = output.values;
  SampleSummary s;
  s.name = output.name;
  s.unit = output.unit;
  s.count = static_cast<int>(samples.size());
  s.mean = std::accumulate(samples.begin(), samples.end(), 0.0) / double(samples.size());
  double ss = 0.0;  // two-pass: no cancellation for a small spread about a large mean
  for (double x : samples) ss += (x - s.mean) * (x - s.mean);
  s.sigma = samples.size() > 1 ? std::sqrt(ss / double(samples.size() - 1)) : 0.0;
  s.p5 = sample_quantile(samples, 0.05);
  s.p50 = sample_quantile(samples, 0.50);
  s.p95 = sample_quantile(samples, 0.95);
  const auto [lo, hi] = std::minmax_element(samples.begin(), samples.end());
  s.min = *lo;
  s.max = *hi;
  return s;
}

std::vector<int> histogram_counts(const std::vector<double>& samples, double min, double max,
                                  int bins) {
  if (!(max > min)) return {static_cast<int>(samples.size())};
  std::vector<int> counts(static_cast<std::size_t>(bins), 0);
  for (double x : samples) {
    const double f = (x - min) / (max - min) * bins;
    const int b = std::clamp(static_cast<int>(std::floor(f)), 0, bins - 1);
    ++counts[static_cast<std::size_t>(b)];
  }
  return counts;
}

void write_uncertainty(const std::vector<OutputSamples>& samples,
                       const std::vector<SampleSummary>& summaries, const std::string& study_name,
                       const std::filesystem::path& folder) {
  std::string csv = "output,unit,count,mean,sigma,p5,p50,p95,min,max\n";
  for (const SampleSummary& s : summaries)
    csv += fmt::format("{},{},{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n",
                       csv_field(s.name), csv_field(s.unit), s.count, s.mean, s.sigma, s.p5, s.p50,
                       s.p95, s.min, s.max);
  write_file(folder / "uncertainty.csv", csv);
  for (std::size_t k = 0; k < summaries.size(); ++k) {
    const SampleSummary& s = summaries[k];
    const std::vector<double>& v = samples[k].values;
    const int bins = std::clamp(static_cast<int>(std::lround(std::sqrt(double(v.size())))), 5, 40);
    const std::vector<int> counts = histogram_counts(v, s.min, s.max, bins);
    const std::string unit = s.unit == "-" ? "" : " [" + s.unit + "]";
    Table t{"histogram_" + file_stem(s.name) + ".csv", {s.name + unit, "points [-]"}, {}};
    const double width = (s.max - s.min) / double(counts.size());
    for (std::size_t b = 0; b < counts.size(); ++b)
      t.rows.push_back({s.min + (double(b) + 0.5) * width, double(counts[b])});
    write_csv(t, folder / t.file_name);
    PlotSpec plot;
    plot.name = "histogram_" + file_stem(s.name);
    plot.csv_file = t.file_name;
    plot.title = fmt::format("{} over {} points (study {})", s.name, s.count, study_name);
    plot.x_label = s.name + unit;
    plot.y_label = "points";
    plot.series = {{"points per bin", 1, 2, "boxes fs solid 0.5"}};
    plot.histogram = true;
    plot.x_markers = {{s.p5, "5 %"}, {s.p50, "50 %"}, {s.p95, "95 %"}};
    render_plot(plot, folder);
  }
}

std::string format_uncertainty(const std::vector<SampleSummary>& summaries) {
  std::string text = "over the points that finished ok (SI): mean, sigma, 5 / 50 / 95 %\n";
  for (const SampleSummary& s : summaries)
    text += fmt::format("  {} [{}] ({} points): {:.6g}, {:.3g}, {:.6g} / {:.6g} / {:.6g}\n", s.name,
                        s.unit, s.count, s.mean, s.sigma, s.p5, s.p50, s.p95);
  return text;
}

}  // namespace microcomp::pipeline
