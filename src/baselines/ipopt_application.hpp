#pragma once

// What both Ipopt baselines share (ipopt_nmpc.hpp, ipopt_multiple_shooting.hpp): the checked
// settings, the Ipopt application with its common options, a solve that never throws, and
// the minimum of one iteration per solve. Private to src/baselines.

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <functional>

#include "idmpc/baselines/ipopt_nmpc.hpp"

namespace idmpc::ipopt_detail {

/// Bounds beyond Ipopt's nlp_{lower,upper}_bound_inf (default -+1e19) mean "no bound".
constexpr double kNoBound = 2e19;

/// Throws idmpc::Error naming `who` and the setting (tol, max_iter, print_level), or an
/// option Ipopt rejects. `hessian_approximation` is "exact" or "limited-memory". No ipopt.opt
/// file is read.
Ipopt::SmartPtr<Ipopt::IpoptApplication> makeApplication(const IpoptNmpcSettings& s, const char* who,
                                                         const char* hessian_approximation);

/// OptimizeTNLP; an exception becomes NonIpopt_Exception_Thrown.
Ipopt::ApplicationReturnStatus optimize(Ipopt::IpoptApplication& app,
                                        const Ipopt::SmartPtr<Ipopt::TNLP>& nlp);
bool converged(Ipopt::ApplicationReturnStatus rc);
int iterationCount(Ipopt::IpoptApplication& app);
IpoptNmpcStatus statusOf(Ipopt::ApplicationReturnStatus rc);

/// The solve that met tol at its starting point (0 iterations) is followed by one of a single
/// iteration from the same point: tol out of reach, max_iter = 1 (ipopt_nmpc.hpp). The
/// settings are restored after it. If that solve fails, `restore_start` is called (the owner
/// puts its starting point back) and 0 is returned, else the iterations it made.
int oneMoreIteration(Ipopt::IpoptApplication& app, const Ipopt::SmartPtr<Ipopt::TNLP>& nlp,
                     const IpoptNmpcSettings& s, const std::function<void()>& restore_start);

}  // namespace idmpc::ipopt_detail
