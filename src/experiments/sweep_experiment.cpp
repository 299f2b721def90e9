#include "idmpc/experiments/sweep_experiment.hpp"
#include "idmpc/experiments/solver_choice.hpp"

#include "idmpc/experiments/closed_loop.hpp"
#include "idmpc/experiments/settings_checks.hpp"
#include "idmpc/experiments/output_file.hpp"
#include "idmpc/experiments/statistics.hpp"
#include "summary_json.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "idmpc/experiments/chain_problem.hpp"
#include "idmpc/error.hpp"
#include "idmpc/mpc/nmpc_controller.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/sim/rigid_body_sim.hpp"

namespace idmpc::experiments {

namespace {

// The paper's Tables 1 and 2 (ms per update, its machine); 0 where it has no cell.
const std::map<int, std::map<int, double>> kPaperId = {
    {4, {{0, 2.5}, {2, 2.5}}},
    {8, {{0, 5.3}, {2, 5.2}, {4, 5.2}}},
    {16, {{0, 12.3}, {2, 12.5}, {4, 12.0}, {6, 12.1}}},
    {24, {{0, 20.8}, {2, 20.7}, {4, 20.8}, {6, 20.8}, {8, 21.0}}},
    {32, {{0, 31.8}, {2, 32.0}, {4, 32.1}, {6, 32.0}, {8, 31.8}}}};
const std::map<int, std::map<int, double>> kPaperFd = {
    {4, {{0, 3.8}, {2, 3.8}}},
    {8, {{0, 9.1}, {2, 9.6}, {4, 9.4}}},
    {16, {{0, 22.6}, {2, 22.1}, {4, 22.0}, {6, 22.2}}},
    {24, {{0, 41.2}, {2, 40.3}, {4, 40.4}, {6, 40.1}, {8, 40.4}}},
    {32, {{0, 64.8}, {2, 64.4}, {4, 65.0}, {6, 65.3}, {8, 64.8}}}};

const std::map<int, std::map<int, double>> kNone;  // no paper figures (the Newton cells)

double paper(const std::map<int, std::map<int, double>>& t, int nj, int np) {
  auto a = t.find(nj);
  if (a == t.end()) return 0.0;
  auto b = a->second.find(np);
  return b == a->second.end() ? 0.0 : b->second;
}

// One cell in closed loop: "id" and "fd" by C/GMRES, "newton-id" and "newton-fd" by the
// Newton real-time iteration on the multiple-shooting form of either (fixed horizon Tf,
// docs/newton.md).
SweepCell runCell(const SweepSettings& s, int nj, int np, const std::string& kind) {
  const Model model = buildChain(nj, np);
  VectorX qref = VectorX::Zero(model.nq);
  qref[0] = -M_PI;
  const bool newton = kind == "newton-id" || kind == "newton-fd";
  const bool fd = kind == "fd" || kind == "newton-fd";
  const std::unique_ptr<OcpProblem> ocp =
      makeChainProblem(model, qref, {s.N, s.Qq, s.Qv, s.Qa, s.R, fd, s.derivatives_vjp});
  const VectorX v0 = VectorX::Zero(model.nv);
  SweepCell cell;
  const ExperimentSolver es{newton ? SolverKind::Newton : SolverKind::CGmres, s.sampling_period, s.Tf, s.alpha,
                            s.h, s.kmax};
  const MpcSolverStack stack = makeMpcSolver(*ocp, experimentSolverSettings(es));
  NmpcController controller(*stack.solver, model);
  // From U = 0 for C/GMRES, the state held for Newton: each solver's own guess.
  cell.initialization = solverStatusName(controller.initialize(0.0, qref, v0));
  RigidBodySim plant(model, s.sampling_period / 10.0);
  plant.reset(qref, v0);
  const int steps = static_cast<int>(std::round(s.duration / s.sampling_period));
  auto control = [&](double t, const VectorX& q, const VectorX& v) {
    const ControlOutput out = controller.update(t, q, v);
    return controlSample(out);
  };
  auto observe = [&](const LoopPeriod& p, const Plant& sim) {
    // A cell diverges when an update fails (its time is not counted) or the arm runs away.
    cell.diverged = p.control.status != 0 || !sim.q().allFinite() ||
                    sim.q().cwiseAbs().maxCoeff() > 1e3;
    return !cell.diverged;
  };
  const LoopStats loop = runClosedLoop(plant, 0.0, s.sampling_period, steps, control, observe);
  const std::vector<double>& times = loop.update_ms;
  const TimingStats stats = timingStats(times);
  cell.mean_ms = stats.mean;
  cell.median_ms = stats.median;
  cell.updates = static_cast<int>(times.size());
  return cell;
}

// The cell of formulation f, or null.
const SweepCell* findCell(const SweepResult& r, const std::string& f, int nj, int np) {
  const auto a = r.cells.find(f);
  if (a == r.cells.end()) return nullptr;
  const auto b = a->second.find(nj);
  if (b == a->second.end()) return nullptr;
  const auto c = b->second.find(np);
  return c == b->second.end() ? nullptr : &c->second;
}

}  // namespace

bool isPaperCell(int nj, int np) { return paper(kPaperId, nj, np) > 0.0; }

bool sweepRunsCell(int nj, int np) {
  return np >= 0 && np < nj && (nj > 32 || isPaperCell(nj, np));
}

SweepResult runSweep(const SweepSettings& s, std::ostream* progress) {
  validate(s);
  SweepResult r;
  for (int nj : s.joints) {
    if (nj < 1) fail("sweep: nJ must be >= 1, got ", nj);
    for (int np : s.passive) {
      if (!sweepRunsCell(nj, np)) {
        if (progress) {
          *progress << "sweep: nJ = " << nj << ", nP = " << np << " skipped (not one of the "
                    << "cells a sweep runs; docs/experiments.md, \"Which cells run\")\n";
        }
        continue;
      }
      // Alternate the formulations cell by cell so that machine drift hits both alike.
      std::vector<std::string> kinds;
      if (s.cgmres) kinds = {"id", "fd"};
      if (s.newton) kinds.insert(kinds.end(), {"newton-id", "newton-fd"});
      for (const std::string& f : kinds) {
        const SweepCell c = runCell(s, nj, np, f);
        r.cells[f][nj][np] = c;
        if (progress) {
          *progress << "sweep: nJ = " << nj << ", nP = " << np << ", " << f << ": ";
          if (c.diverged) {
            *progress << "diverged after " << c.updates << " updates\n";
          } else {
            *progress << std::fixed << std::setprecision(3) << c.mean_ms << " ms per update ("
                      << c.updates << " updates)\n" << std::defaultfloat;
          }
        }
      }
    }
  }
  return r;
}

namespace {

// One markdown table of the sweep: a row per nJ, a column per nP, cellText(nJ, nP) in each.
template <class CellText>
void writeTable(std::ostream& os, const SweepSettings& s, const char* title, CellText&& cellText) {
  os << "\n" << title << "\n\n| nJ \\ nP |";
  for (int np : s.passive) os << " " << np << " |";
  os << "\n|---|";
  for (size_t k = 0; k < s.passive.size(); ++k) os << "---|";
  os << "\n";
  for (int nj : s.joints) {
    os << "| " << nj << " |";
    for (int np : s.passive) os << " " << cellText(nj, np) << " |";
    os << "\n";
  }
}

// A cell's mean update (or "diverged", "-" when it did not run), the paper's beside it.
template <class PaperTable>
std::string measuredCell(const SweepResult& r, const std::string& kind, int nj, int np, const PaperTable& paper_table) {
  const SweepCell* cell = findCell(r, kind, nj, np);
  if (!cell) return "-";
  std::ostringstream c;
  c << std::fixed << std::setprecision(2);
  if (cell->diverged) {
    c << "diverged";
  } else {
    c << cell->mean_ms;
  }
  const double p = paper(paper_table, nj, np);
  if (p > 0.0) c << " (paper " << std::setprecision(1) << p << ")";
  return c.str();
}

// The ratio of two kinds' mean update in a cell ("-" where one is missing or diverged), with
// the paper's ratio of C/GMRES (ID) to (FD) beside it when asked.
std::string ratioCell(const SweepResult& r, const std::string& num, const std::string& den, bool with_paper, int nj,
                      int np) {
  const SweepCell* a = findCell(r, num, nj, np);
  const SweepCell* b = findCell(r, den, nj, np);
  if (!a || !b) return "-";
  std::ostringstream c;
  c << std::fixed << std::setprecision(2);
  if (a->diverged || b->diverged) {
    c << "-";
  } else {
    c << a->mean_ms / b->mean_ms;
  }
  const double p = paper(kPaperFd, nj, np);
  if (with_paper && p > 0.0) c << " (paper " << paper(kPaperId, nj, np) / p << ")";
  return c.str();
}

}  // namespace

std::string sweepTables(const SweepSettings& s, const SweepResult& r) {
  std::ostringstream os;
  os << std::fixed;
  os << "Mean wall time per update [ms], including the torque of eq. (33); N = " << s.N
     << ", kmax = " << s.kmax << ", derivatives: " << (s.derivatives_vjp ? "vjp" : "matrix")
     << ". In brackets the paper's figures (its machines).\n";
  auto measured = [&](const char* title, const char* kind, const auto& paper_table) {
    writeTable(os, s, title, [&](int nj, int np) { return measuredCell(r, kind, nj, np, paper_table); });
  };
  if (r.cells.count("id")) {
    measured("Table 1: C/GMRES (ID)", "id", kPaperId);
    measured("Table 2: C/GMRES (FD)", "fd", kPaperFd);
  }
  if (r.cells.count("newton-id")) {
    measured("Newton (ID), real-time iteration", "newton-id", kNone);
    measured("Newton (FD), real-time iteration", "newton-fd", kNone);
  }
  auto ratio = [&](const char* title, const std::string& num, const std::string& den, bool with_paper) {
    if (!r.cells.count(num) || !r.cells.count(den)) return;
    writeTable(os, s, title, [&](int nj, int np) { return ratioCell(r, num, den, with_paper, nj, np); });
  };
  ratio("ID / FD", "id", "fd", true);
  ratio("Newton: ID / FD", "newton-id", "newton-fd", false);
  ratio("Newton (ID) / C/GMRES (ID)", "newton-id", "id", false);
  return os.str();
}

void writeSweep(const std::string& dir, const SweepSettings& s, const SweepResult& r) {
  nlohmann::json j;
  for (const auto& [f, by_nj] : r.cells) {
    for (const auto& [nj, by_np] : by_nj) {
      for (const auto& [np, c] : by_np) {
        j[f][std::to_string(nj)][std::to_string(np)] =
            c.diverged ? nlohmann::json("diverged") : nlohmann::json(c.mean_ms);
        j["initialization"][f][std::to_string(nj)][std::to_string(np)] = c.initialization;
        const char* ratio_key = f == "id" ? "ratio" : f == "newton-id" ? "newton_ratio" : nullptr;
        const SweepCell* b = findCell(r, f == "id" ? "fd" : "newton-fd", nj, np);
        if (ratio_key && b) {
          j[ratio_key][std::to_string(nj)][std::to_string(np)] =
              c.diverged || b->diverged ? nlohmann::json("diverged")
                                        : nlohmann::json(c.mean_ms / b->mean_ms);
        }
      }
    }
  }
  for (const auto& [nj, by_np] : kPaperId) {
    for (const auto& [np, ms] : by_np) {
      j["paper"]["id"][std::to_string(nj)][std::to_string(np)] = ms;
      j["paper"]["fd"][std::to_string(nj)][std::to_string(np)] = kPaperFd.at(nj).at(np);
    }
  }
  j["settings"] = settingsJson(sweepSettingsTable(), s);
  j["settings"]["solvers"] = {{"cgmres", s.cgmres}, {"newton", s.newton}};
  writeOutputFile("sweep", dir + "/summary.json",
                  [&](std::ostream& out) { out << j.dump(2) << "\n"; });
  writeOutputFile("sweep", dir + "/tables.md", [&](std::ostream& md) { md << sweepTables(s, r); });
}

}  // namespace idmpc::experiments
