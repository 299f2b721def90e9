#pragma once

// The paper's second experiment (section 4.2, docs/experiments.md): the time per C/GMRES update of
// the inverse- and forward-dynamics formulations on chains of nJ joints with nP passive tip
// joints, in closed loop, the two formulations alternating cell by cell in one process.

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "idmpc/experiments/settings_table.hpp"

namespace idmpc::experiments {

struct SweepSettings {
  std::vector<int> joints = {4, 8, 16, 24, 32};
  std::vector<int> passive = {0, 2, 4, 6, 8};
  double duration = 1.0;  // simulated seconds per cell
  int N = 50;
  int kmax = 10;
  double Tf = 1.0, alpha = 1.0, sampling_period = 1e-3, h = 1e-8;
  double Qq = 1.0, Qv = 0.1, Qa = 0.1, R = 0.01;
  bool derivatives_vjp = true;
  /// Which solvers run each cell: C/GMRES (the paper's "id" and "fd" cells), the Newton
  /// real-time iteration on either formulation ("newton-id" and "newton-fd" cells;
  /// docs/newton.md), or both.
  bool cgmres = true, newton = false;
};

/// Every setting of the sweep with its key, flag, name, help and range (settings_table.hpp).
const SettingsTable<SweepSettings>& sweepSettingsTable();

/// The paper's cells: nJ = 4: nP 0, 2; 8: 0-4; 16: 0-6; 24 and 32: 0-8.
bool isPaperCell(int nj, int np);

/// The cells runSweep runs (docs/experiments.md, "Which cells run"): 0 <= nP < nJ, and for
/// nJ <= 32 only the paper's.
bool sweepRunsCell(int nj, int np);

struct SweepCell {
  bool diverged = false;
  std::string initialization;  ///< the Newton-GMRES initialisation's status (solverStatusName)
  double mean_ms = 0.0, median_ms = 0.0;
  int updates = 0;
};

struct SweepResult {
  // [formulation "id"|"fd"|"newton-id"|"newton-fd"][nJ][nP]
  std::map<std::string, std::map<int, std::map<int, SweepCell>>> cells;
};

SweepResult runSweep(const SweepSettings& s, std::ostream* progress);

/// DIR/summary.json, DIR/tables.md.
void writeSweep(const std::string& dir, const SweepSettings& s, const SweepResult& r);
/// The tables of every formulation that ran (the paper's beside C/GMRES's) and their
/// ratios, as markdown.
std::string sweepTables(const SweepSettings& s, const SweepResult& r);

}  // namespace idmpc::experiments
