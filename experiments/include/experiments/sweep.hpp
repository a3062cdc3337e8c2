#pragma once
// Experiments as sweeps of closed-loop walks: a base walk config, a grid of overrides and a list of cases,
// run in parallel local processes (or as a Slurm job array), merged into one table, with figures and a
// notebook that reproduces them.
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace experiments {

/// One walk of a sweep: its id (the run folder's name), the overrides that define it ("key.path" →
/// YAML value, in order) and the resolved walk config (YAML text, validated).
struct SweepRun {
  std::string id;
  std::vector<std::pair<std::string, std::string>> overrides;
  std::vector<std::pair<std::string, std::string>> labels;  ///< case group → the case's label (its `_label`)
  std::string config;
};

/// A sweep file:
///   name: reproduction
///   description: ...
///   figures: reproduction      # which figure set draws it: reproduction | compensation | penalty | robustness | binding | none
///   base: {scenario: forward, controller: {...}}   # a walk config (experiments/configs/walk.yaml)
///   grid: {scenario: [forward, s-curve], controller.solver: [ddp, ipopt]}  # the cartesian product ...
///   cases: [{controller.variant: linear}, ...]                             # ... times these (default: one empty case)
///   cases: {floor: [{_label: slippery, ...}, ...], mpc: [...]}  # or named groups: every case of one with every
///                                                               # case of the next; `_label` names a case (column case_floor)
/// Every run's config is checked strictly before anything runs (an unknown key names the run and the key).
struct Sweep {
  std::string name, description, figures = "none";
  std::vector<SweepRun> runs;
  std::vector<std::string> axes;  ///< the override keys, in order of appearance (the table's first columns)

  static Sweep load(const std::string& path);
  static Sweep parse(const YAML::Node& node, const std::string& source);
};

/// How to run it.
struct SweepOptions {
  std::string outDir;        ///< runs/<name> by default
  std::string walkBinary;    ///< the solo12_walk executable
  int jobs = 1;              ///< parallel local processes
  bool slurm = false;        ///< submit a Slurm job array (sbatch --wait) instead
  std::string slurmOptions;  ///< extra sbatch options, e.g. "--partition=debug"
  bool progress = true;      ///< a progress bar on stderr
};

/// Runs every walk of the sweep that has no summary yet (so an interrupted sweep resumes), each in its
/// own process writing <outDir>/<id>/ and <outDir>/<id>/log.txt, then merges. Returns the number of
/// runs whose process failed (a walk that falls is a result, not a failure).
int runSweep(const Sweep& sweep, const SweepOptions& options);

/// Merges the run folders into <outDir>/results.csv and results.md (one row per run: the overrides,
/// then the summary), draws the sweep's figures (SVG) and writes <outDir>/<name>.ipynb, a notebook that
/// loads the same files with pandas and draws the figures with matplotlib.
void mergeSweep(const Sweep& sweep, const std::string& outDir);

/// The sweep's notebook (nbformat 4.5 JSON): it loads results.csv and the runs' timeseries.csv with pandas
/// from its own folder (or from runs/<name> when opened from notebooks-export/) and draws the figures.
std::string notebook(const Sweep& sweep);

}  // namespace experiments
