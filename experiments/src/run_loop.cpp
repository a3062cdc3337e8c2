#include "experiments/run_loop.hpp"

#include <stdexcept>

namespace experiments {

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
