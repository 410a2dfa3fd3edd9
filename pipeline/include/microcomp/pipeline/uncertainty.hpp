// What a sampled study (Monte Carlo, Latin hypercube, or a fit's covariance)
// says about its outputs: for each output, over the points that finished ok,
// the mean, the standard deviation and the 5/50/95 percentiles, written as
// DIR/uncertainty.csv, and a histogram per output (histogram_<name>.csv and
// its plot, the percentiles marked).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace microcomp::pipeline {

/// An output's values over a study's points that finished ok.
struct OutputSamples {
  std::string name;  // the parameters.json name
  std::string unit;  // SI
  std::vector<double> values;
};

/// One output over a study's samples.
struct SampleSummary {
  std::string name;  // the parameters.json name
  std::string unit;  // SI
  int count = 0;     // points with a value (status ok)
  double mean = 0.0;
  double sigma = 0.0;  // sample standard deviation (n - 1); 0 for one sample
  double p5 = 0.0, p50 = 0.0, p95 = 0.0;
  double min = 0.0, max = 0.0;
};

/// The p-quantile (0 <= p <= 1) of samples: linear between the order statistics
/// x_(k) at k = p (n - 1) (Hyndman and Fan's definition 7, NumPy's default).
/// Throws std::invalid_argument on no samples.
double sample_quantile(std::vector<double> samples, double p);

/// Mean, sigma, percentiles, min and max of the samples (at least one value).
SampleSummary summarize_samples(const OutputSamples& samples);

/// Bin counts of a histogram of the samples over [min, max] in `bins` equal bins
/// (the last closed); one bin of width 0 when every sample is the same.
std::vector<int> histogram_counts(const std::vector<double>& samples, double min, double max,
                                  int bins);

/// Writes folder/uncertainty.csv (one row per summary) and, per output,
/// histogram_<name>.csv with its plot (bins: the square root of the count, 5 to 40).
/// `summaries[k]` summarises `samples[k]`; `study_name` titles the plots.
void write_uncertainty(const std::vector<OutputSamples>& samples,
                       const std::vector<SampleSummary>& summaries, const std::string& study_name,
                       const std::filesystem::path& folder);

/// The summaries as the terminal shows them, one line per output.
std::string format_uncertainty(const std::vector<SampleSummary>& summaries);

}  // namespace microcomp::pipeline
