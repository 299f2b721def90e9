#include "ipopt_application.hpp"

#include <IpSolveStatistics.hpp>

#include <cmath>

#include "idmpc/error.hpp"

namespace idmpc::ipopt_detail {

Ipopt::SmartPtr<Ipopt::IpoptApplication> makeApplication(const IpoptNmpcSettings& s, const char* who,
                                                         const char* hessian_approximation) {
  if (!(s.tol > 0.0) || !std::isfinite(s.tol)) fail(who, ": tol must be positive and finite, got ", s.tol);
  if (s.max_iter < 0) fail(who, ": max_iter must be >= 0, got ", s.max_iter);
  if (s.print_level < 0 || s.print_level > 12) {
    fail(who, ": print_level must be in 0..12, got ", s.print_level);
  }
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication();
  Ipopt::OptionsList& opt = *app->Options();
  auto require = [who](bool ok, const char* name, const auto& value) {
    if (!ok) fail(who, ": Ipopt rejected option ", name, " = ", value);
  };
  require(opt.SetStringValue("sb", "yes"), "sb", "yes");
  require(opt.SetIntegerValue("print_level", s.print_level), "print_level", s.print_level);
  require(opt.SetNumericValue("tol", s.tol), "tol", s.tol);
  require(opt.SetIntegerValue("max_iter", s.max_iter), "max_iter", s.max_iter);
  require(opt.SetStringValue("hessian_approximation", hessian_approximation), "hessian_approximation",
          hessian_approximation);
  require(opt.SetStringValue("linear_solver", s.linear_solver), "linear_solver", s.linear_solver);
  // "" skips reading an ipopt.opt file from the working directory.
  if (app->Initialize("") != Ipopt::Solve_Succeeded) fail(who, ": Ipopt failed to initialize");
  return app;
}

Ipopt::ApplicationReturnStatus optimize(Ipopt::IpoptApplication& app,
                                        const Ipopt::SmartPtr<Ipopt::TNLP>& nlp) {
  try {
    return app.OptimizeTNLP(nlp);
  } catch (...) {
    return Ipopt::NonIpopt_Exception_Thrown;
  }
}

bool converged(Ipopt::ApplicationReturnStatus rc) {
  return rc == Ipopt::Solve_Succeeded || rc == Ipopt::Solved_To_Acceptable_Level;
}

int iterationCount(Ipopt::IpoptApplication& app) {
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app.Statistics();
  return Ipopt::IsValid(stats) ? stats->IterationCount() : 0;
}

IpoptNmpcStatus statusOf(Ipopt::ApplicationReturnStatus rc) {
  if (converged(rc)) return IpoptNmpcStatus::Solved;
  if (rc == Ipopt::Maximum_Iterations_Exceeded) return IpoptNmpcStatus::MaxIterations;
  return IpoptNmpcStatus::Failed;
}

int oneMoreIteration(Ipopt::IpoptApplication& app, const Ipopt::SmartPtr<Ipopt::TNLP>& nlp,
                     const IpoptNmpcSettings& s, const std::function<void()>& restore_start) {
  Ipopt::OptionsList& opt = *app.Options();
  opt.SetNumericValue("tol", 1e-300);
  opt.SetIntegerValue("max_iter", 1);
  const Ipopt::ApplicationReturnStatus rc = optimize(app, nlp);
  opt.SetNumericValue("tol", s.tol);
  opt.SetIntegerValue("max_iter", s.max_iter);
  if (rc != Ipopt::Maximum_Iterations_Exceeded && !converged(rc)) {
    restore_start();
    return 0;
  }
  return iterationCount(app);
}

}  // namespace idmpc::ipopt_detail
