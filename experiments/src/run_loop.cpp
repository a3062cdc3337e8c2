#include "experiments/run_loop.hpp"

#include <stdexcept>

#include "run_folder.hpp"
#include "sim/bullet_simulation.hpp"

namespace experiments {

namespace {

BaseMotion estimatedMotion(const robot::BaseEstimate& e) {
  const robot::Matrix3 R = e.orientation.toRotationMatrix();
  return {detail::headingVelocity(R, e.linearVelocityWorld, R * e.angularVelocity), e.q.head<3>(), e.rpy};
}

BaseMotion trueMotion(const sim::GroundTruth& gt) {
  const robot::Matrix3 R = Eigen::Quaterniond(gt.q[6], gt.q[3], gt.q[4], gt.q[5]).toRotationMatrix();
  return {detail::headingVelocity(R, R * gt.v.head<3>(), R * gt.v.segment<3>(3)), gt.q.head<3>(), robot::rpyFromRotation(R)};
}

}  // namespace

LoopResult runTicks(wbc::Controller& controller, RunTarget& target, long ticks,
                    const std::vector<TickObserver*>& observers, const std::atomic<bool>* stop) {
  LoopResult result;
  Tick tick;
  tick.dt = target.robot().controlPeriod();
  tick.record = &controller.record();
  try {
    for (long k = 0; k < ticks; ++k) {
      tick.index = k;
      tick.timing = target.waitForTick(k);
      if (stop && stop->load()) {
        throw std::runtime_error("interrupted at t = " + std::to_string(static_cast<double>(k) * tick.dt) + " s");
      }
      controller.step(target.robot());
      target.afterTick(k);
      result.ticks = k + 1;
      tick.truth = target.truth();
      tick.estimated = estimatedMotion(controller.record().estimate);  // once a tick, for every observer
      tick.motion = tick.truth ? trueMotion(*tick.truth) : tick.estimated;
      for (TickObserver* o : observers) {
        if (!o->onTick(tick)) {
          result.stopped = true;
          break;
        }
      }
      if (result.stopped) break;
    }
  } catch (const std::exception& e) {
    result.error = e.what();
  }
  return result;
}

}  // namespace experiments
