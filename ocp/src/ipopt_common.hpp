#pragma once
// Helpers shared by the Ipopt users of ocp/ (internal).
#include <coin/IpIpoptApplication.hpp>

#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>

#include "ocp/ipopt_mpc.hpp"
#include "ocp/sparse_ldlt.hpp"
#include "robot/config.hpp"

namespace ocp {

inline const char* statusName(Ipopt::ApplicationReturnStatus s, bool deadline) {
  if (deadline) return "deadline";  // (stopped by the callback, or by the model clock's iteration budget)
  switch (s) {
    case Ipopt::Solve_Succeeded: return "success";
    case Ipopt::Solved_To_Acceptable_Level: return "acceptable";
    case Ipopt::Infeasible_Problem_Detected: return "infeasible";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "search-direction-too-small";
    case Ipopt::Diverging_Iterates: return "diverging";
    case Ipopt::User_Requested_Stop: return "user-stop";
    case Ipopt::Feasible_Point_Found: return "feasible-point";
    case Ipopt::Maximum_Iterations_Exceeded: return "max-iterations";
    case Ipopt::Restoration_Failed: return "restoration-failed";
    case Ipopt::Error_In_Step_Computation: return "step-computation-error";
    case Ipopt::Maximum_CpuTime_Exceeded: return "max-cpu-time";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "not-enough-degrees-of-freedom";
    case Ipopt::Invalid_Problem_Definition: return "invalid-problem";
    case Ipopt::Invalid_Option: return "invalid-option";
    case Ipopt::Invalid_Number_Detected: return "invalid-number";
    default: return "ipopt-error";
  }
}

// Sets one option by Ipopt's name: integer, number or string, whichever Ipopt accepts.
inline void setOption(Ipopt::OptionsList& options, const std::string& name, const std::string& value) {
  char* end = nullptr;
  const long asInt = std::strtol(value.c_str(), &end, 10);
  if (end && *end == '\0' && !value.empty() && options.SetIntegerValue(name, static_cast<Ipopt::Index>(asInt))) return;
  const double asNumber = std::strtod(value.c_str(), &end);
  if (end && *end == '\0' && !value.empty()) {
    if (!std::isfinite(asNumber)) {
      throw robot::config::ConfigError("Ipopt option '" + name + "' = '" + value + "': must be a finite number");
    }
    if (options.SetNumericValue(name, asNumber)) return;
  }
  if (options.SetStringValue(name, value)) return;
  throw robot::config::ConfigError("Ipopt option '" + name + "' = '" + value +
                                   "' was rejected by Ipopt (unknown name, wrong type or out of range)");
}

// Sets the options; linear_solver "ldlt" is our SparseLdlt, in Ipopt's MA27 slot.
inline void setOptions(Ipopt::OptionsList& o, const std::map<std::string, std::string>& options) {
  for (const auto& [name, value] : options) {
    if (name == "linear_solver" && value == "ldlt") {
      registerIpoptLinearSolver();
      setOption(o, name, "ma27");
    } else {
      setOption(o, name, value);
    }
  }
}

// The process-wide lock when the settings use MUMPS (not thread-safe), none with ours (validate()
// requires linear_solver).
inline std::unique_lock<std::mutex> solverLock(const IpoptSettings& s) {
  if (s.options.at("linear_solver") == "mumps") return std::unique_lock<std::mutex>(ipoptMutex());
  return {};
}

}  // namespace ocp
