// The committed baseline of the bag regression suite (test/regression/baseline.yaml) and the
// comparison of a run with it. scripts/regression_baseline.py writes the file (margin rule in
// its header and in docs/REGRESSION.md); this side only reads it:
//   upper figures (ATE, end drift, rotation error): the mean over the seeds must not exceed
//     measured + margin;
//   lower figures (points fused, poses): the mean must not fall below measured - margin;
//   exact figures (scans, points accepted, refusals, saturated IMU channel-samples): per seed,
//     equal to the baseline (the adapters and the data are deterministic).
#pragma once

#include <string>
#include <vector>

#include "case_run.hpp"

namespace pointwise_lio::regression {

struct Check {
  std::string figure;
  std::string rule;   ///< "<=", ">=" or "=="
  double value = 0.0;  ///< this run (mean over seeds for upper/lower)
  double limit = 0.0;  ///< what it is compared with
  double measured = 0.0;  ///< the baseline's figure
  bool ok = false;
  std::string detail;  ///< per-seed text for exact figures
};

struct CaseVerdict {
  bool has_baseline = false;
  std::string problem;        ///< e.g. "seeds differ": the baseline must be rewritten
  std::vector<Check> checks;
};

/// The committed baseline path: <source>/test/regression/baseline.yaml.
std::string baselinePath();

/// A figure of one seed by the name used in baseline.yaml (throws on an unknown name).
double seedFigure(const SeedResult& s, const std::string& name);

/// Compares the seeds' results of `c` with the baseline file.
CaseVerdict compareSimulated(const std::string& baseline_path, const SimulatedCase& c,
                             const std::vector<SeedResult>& seeds);
CaseVerdict compareReal(const std::string& baseline_path, const RealCase& c,
                        const ros1::RunnerStats& stats);

/// One line per check: figure, value, rule, limit, measured, ok.
std::string formatChecks(const std::string& name, const CaseVerdict& verdict);

}  // namespace pointwise_lio::regression
