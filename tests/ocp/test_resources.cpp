// The limits of a setting (docs/layers.md, "Threads"): a thread team has at most the
// machine's cores, a problem or solver whose storage exceeds the memory this process can get
// is refused with the figure before it is allocated, and a run that asks for more threads than
// cores says so once. The checks that need a resource limit, or that hung before, run in a
// child process with an alarm (support/child_process.hpp).

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "idmpc/error.hpp"
#include "idmpc/experiments/settings_checks.hpp"
#include "idmpc/ocp/forward_dynamics_ocp.hpp"
#include "idmpc/ocp/forward_dynamics_shooting.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/ocp/multiple_shooting.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/data.hpp"
#include "idmpc/solvers/cgmres_solver.hpp"
#include "idmpc/solvers/newton_solver.hpp"
#include "idmpc/util/memory.hpp"
#include "idmpc/util/parallel_for.hpp"
#include "ocp/ocp_fixtures.hpp"
#include "support/child_process.hpp"

namespace idmpc::test {
namespace {

constexpr double kMB = 1e6;

// "" when `run` throws an idmpc::Error whose message holds every one of `parts`, else what
// happened instead.
template <class Run>
std::string expectError(Run&& run, std::initializer_list<const char*> parts) {
  std::string message;
  try {
    run();
    return "no error";
  } catch (const Error& e) {
    message = e.what();
  } catch (const std::exception& e) {
    return std::string("not an idmpc::Error: ") + e.what();
  }
  for (const char* part : parts) {
    if (message.find(part) == std::string::npos)
      return "the message lacks '" + std::string(part) + "': " + message;
  }
  return "";
}

// Every team of a formulation or a shooting problem has at most the cores: a request of more
// (InverseDynamicsOcpSettings::threads, the threads of ForwardDynamicsShootingProblem) is
// lowered. Before, ForwardDynamicsShootingProblem(ocp, 1000000) tried a million threads and
// hung once one could not be created; hence the child and its alarm.
TEST(Threads, EveryTeamHasAtMostTheCores) {
  const std::string failure = runInChild(
      [] {
        const int cores = hardwareThreads();
        const int N = 4 * cores + 8;
        OcpCase id = makeOcpCase("arm");
        InverseDynamicsOcpSettings is;
        is.N = N;
        is.threads = cores + 6;
        InverseDynamicsOcp ocp(*id.model, id.stage, id.terminal, is);
        if (ocp.threads() != cores)
          return "InverseDynamicsOcp has " + std::to_string(ocp.threads()) + " threads";
        MultipleShootingProblem ms(ocp);
        if (ms.threads() != cores)
          return "MultipleShootingProblem has " + std::to_string(ms.threads()) + " threads";
        OcpCase fd = makeOcpCase("arm", true);
        ForwardDynamicsOcpSettings fs;
        fs.N = N;
        ForwardDynamicsOcp fd_ocp(*fd.model, fd.stage, fd.terminal, fs);
        ForwardDynamicsShootingProblem fd_ms(fd_ocp, 1000000);
        if (fd_ms.threads() != cores) {
          return "ForwardDynamicsShootingProblem has " + std::to_string(fd_ms.threads()) +
                 " threads";
        }
        // The caller and three teams of cores - 1 workers each.
        const int threads = threadCount();
        if (threads > 1 + 3 * (cores - 1)) return std::to_string(threads) + " threads run";
        // All hardware threads for 0, and never more than the stages.
        is.threads = 0;
        is.N = 1;
        InverseDynamicsOcp one_stage(*id.model, id.stage, id.terminal, is);
        if (one_stage.threads() != 1)
          return "N = 1 has " + std::to_string(one_stage.threads()) + " threads";
        return std::string();
      },
      120);
  EXPECT_EQ(failure, "");
}

TEST(Threads, TeamSizeLowersARequestToTheCoresAndTheItems) {
  const int cores = hardwareThreads();
  EXPECT_EQ(teamSize(0, 1000), cores);
  EXPECT_EQ(teamSize(1000, 1000), cores);
  EXPECT_EQ(teamSize(1, 1000), 1);
  EXPECT_EQ(teamSize(1000, 1), 1);
  EXPECT_EQ(teamSize(-3, 1000), cores);
}

// The swing-up's C/GMRES at --N 10000: the Newton-GMRES initialisation's Krylov basis has
// dimU = 50,000 columns of dimU entries (newton_kmax = dimU by default), 40 GB with its
// Hessenberg matrix. Before, it was allocated and ended in std::bad_alloc (or swapping); now
// the solver refuses it, with the figure, before anything is allocated. The limit is an
// address-space margin of 1 GB, in a child.
TEST(Memory, CGmresRefusesKrylovBasesBeyondWhatTheProcessCanGet) {
  const std::string failure = runInChild(
      [] {
        OcpCase c = makeOcpCase("arm");
        InverseDynamicsOcpSettings s;
        s.N = 10000;
        InverseDynamicsOcp ocp(*c.model, c.stage, c.terminal, s);
        if (ocp.dimU() != 50000) return "dimU = " + std::to_string(ocp.dimU());
        if (!limitAddressSpace(1000 * kMB)) return std::string("setrlimit failed");
        return expectError([&] { CGmresSolver solver(ocp, CGmresSettings{}); },
                           {"CGmresSolver: the Krylov bases",
                            "newton_kmax = 50000",
                            "dimU = 50000",
                            "would need about 40 GB",
                            "ulimit -v"});
      },
      120);
  EXPECT_EQ(failure, "");
  // Without a limit too, where the machine has less than what is asked: 3 x 10^6 unknowns.
  class Huge final : public OcpProblem {
   public:
    int dimU() const override { return 3000000; }
    int dimX() const override { return 2; }
    void residual(double, const VectorX&, double, const VectorX&, VectorX&) override {}
    void predictState(const VectorX& x, const VectorX&, double, VectorX& x_next) override {
      x_next = x;
    }
    const VectorX& appliedTorque(const VectorX& x, const VectorX&) override { return x; }
    const VectorX& inequalityValues(int) const override { return none_; }
    VectorX none_;
  } huge;
  EXPECT_EQ(
      expectError([&] { CGmresSolver solver(huge, CGmresSettings{}); },
                  {"newton_kmax = 3000000", "would need about 144 TB", "a smaller newton_kmax"}),
      "");
}

// A horizon whose stages cannot be held is refused before they are allocated, with N, one
// stage's bytes and the total: the formulations (their StageData), the shooting problems
// (data, workspaces, linearisations) and the Newton solver (LQ blocks, Riccati gains). Each
// gets an address-space margin below its own need, in a child, once what it is built on
// exists. Before, each ran out in std::bad_alloc part-way.
TEST(Memory, StagesBeyondWhatTheProcessCanGetAreRefusedBeforeTheyAreAllocated) {
  const std::string failure = runInChild(
      [] {
        OcpCase c = makeOcpCase("anymal");
        InverseDynamicsOcpSettings s;
        s.contacts = c.contacts;
        s.N = 20000;
        std::string e;
        if (!limitAddressSpace(200 * kMB)) return std::string("setrlimit failed");
        e = expectError(
            [&] { InverseDynamicsOcp ocp(*c.model, c.stage, c.terminal, s, c.constraints); },
            {"InverseDynamicsOcp: N = 20000 stages of",
             "each (the stage data)",
             "ulimit -v",
             "use fewer stages"});
        if (!e.empty()) return "InverseDynamicsOcp: " + e;
        OcpCase f = makeOcpCase("anymal", true);
        ForwardDynamicsOcpSettings fs;
        fs.N = 20000;
        e = expectError([&] { ForwardDynamicsOcp ocp(*f.model, f.stage, f.terminal, fs); },
                        {"ForwardDynamicsOcp: N = 20000 stages of"});
        if (!e.empty()) return "ForwardDynamicsOcp: " + e;
        liftAddressSpaceLimit();

        s.N = 3000;
        InverseDynamicsOcp ocp(*c.model, c.stage, c.terminal, s, c.constraints);
        if (!limitAddressSpace(100 * kMB)) return std::string("setrlimit failed");
        e = expectError([&] { MultipleShootingProblem ms(ocp); },
                        {"MultipleShootingProblem: N = 3000 stages of"});
        if (!e.empty()) return "MultipleShootingProblem: " + e;
        liftAddressSpaceLimit();

        fs.N = 3000;
        ForwardDynamicsOcp fd(*f.model, f.stage, f.terminal, fs);
        if (!limitAddressSpace(100 * kMB)) return std::string("setrlimit failed");
        e = expectError([&] { ForwardDynamicsShootingProblem ms(fd); },
                        {"ForwardDynamicsShootingProblem: N = 3000 stages of"});
        if (!e.empty()) return "ForwardDynamicsShootingProblem: " + e;
        liftAddressSpaceLimit();

        MultipleShootingProblem ms(ocp);
        if (!limitAddressSpace(100 * kMB)) return std::string("setrlimit failed");
        e = expectError([&] { NewtonSolver solver(ms, NewtonSettings{}); },
                        {"NewtonSolver: N = 3000 stages of"});
        if (!e.empty()) return "NewtonSolver: " + e;
        return std::string();
      },
      300);
  EXPECT_EQ(failure, "");
}

// The rigid-body workspace of a long chain: about 12 nv^2 doubles, 9.6 GB at buildChain's
// limit of 10,000 links; refused beyond what the process can get.
TEST(Memory, DataBeyondWhatTheProcessCanGetIsRefused) {
  const std::string failure = runInChild(
      [] {
        const Model chain = buildChain(4000);  // 1.5 GB of Data
        if (!limitAddressSpace(500 * kMB)) return std::string("setrlimit failed");
        return expectError(
            [&] { Data data(chain); },
            {"Data: the workspace of a model of nv = 4000", "would need about 1.5", "ulimit -v"});
      },
      120);
  EXPECT_EQ(failure, "");
}

TEST(Memory, TheLimitIsTheSmallestOfTheMachineAndTheProcessLimits) {
  const MemoryLimit machine = memoryLimit();
  EXPECT_GT(machine.bytes, 0.0);
  const std::string failure = runInChild(
      [] {
        if (!limitAddressSpace(300 * kMB)) return std::string("setrlimit failed");
        const MemoryLimit limit = memoryLimit();
        if (std::string(limit.source) != "the address-space limit, ulimit -v")
          return std::string(limit.source);
        if (!(limit.bytes > 250 * kMB && limit.bytes <= 350 * kMB))
          return std::to_string(limit.bytes);
        return std::string();
      },
      60);
  EXPECT_EQ(failure, "");
  EXPECT_EQ(formatBytes(40.0e9), "40 GB");
  EXPECT_EQ(formatBytes(1.34e12), "1.34 TB");
  EXPECT_EQ(formatBytes(512.0), "512 B");
}

// buildChain refuses more than 10,000 links with the figure; loadModel("chain:N") too. Before,
// chain:1000000 ran for hours (Model::addBody is linear per body).
TEST(Limits, ChainsOfMoreThanTenThousandLinksAreRefused) {
  EXPECT_EQ(expectError([] { buildChain(10001); },
                        {"buildChain: at most 10000 links, got 10001", "9.6 GB"}),
            "");
  EXPECT_EQ(expectError([] { loadModel("chain:1000000"); }, {"at most 10000 links, got 1000000"}),
            "");
  EXPECT_EQ(buildChain(10000, 3).nv, 10000);
}

// A request above the cores is noted once per process, in the CLI's words.
// In a child: "once" is per process.
TEST(Threads, ARunNotesOnceThatItsThreadsWereLowered) {
  const std::string failure = runInChild(
      [] {
        const int cores = hardwareThreads();
        std::ostringstream first, second, none;
        experiments::noteLoweredThreads(cores, &none);
        experiments::noteLoweredThreads(0, &none);
        if (!none.str().empty()) return "a note for no lowering: " + none.str();
        experiments::noteLoweredThreads(cores + 6, &first);
        const std::string expected = "idmpc: note: --threads " + std::to_string(cores + 6) +
                                     " lowered to " + std::to_string(cores) +
                                     ", the machine's cores\n";
        if (first.str() != expected) return "the note reads: " + first.str();
        experiments::noteLoweredThreads(cores + 6, &second);
        if (!second.str().empty()) return "a second note: " + second.str();
        return std::string();
      },
      60);
  EXPECT_EQ(failure, "");
}

}  // namespace
}  // namespace idmpc::test
