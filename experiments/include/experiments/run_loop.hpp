#pragma once
// The tick loop every run drives. The simulated walk (solo12_walk, against Bullet) and the hardware run
// (solo12_run, against a board over the network) are the same loop against two robot interfaces; what a
// run records (the time series, its metrics, figures, the replay) is done by observers of its ticks.
#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include "robot/interface.hpp"
#include "wbc/controller.hpp"

namespace sim {
struct GroundTruth;  // sim/bullet_simulation.hpp: what a simulation knows that a robot does not
}

namespace experiments {

/// The wall-clock timing of one tick of a real-time run (s, robot::realtime::now()'s clock).
struct TickTiming {
  double due = 0.0, wake = 0.0, end = 0.0;  ///< when the tick was due, woke up, finished read-compute-send
  double period = 0.0;                      ///< since the previous wake-up (the control period at tick 0)
  double sensorAge = NAN;                   ///< age of the newest sensor data when the tick ended
};

/// The base in its heading frame: velocity (forward, lateral m/s, yaw rate rad/s), position in the
/// odometry/world frame (m), roll-pitch-yaw (rad).
struct BaseMotion {
  robot::Vector3 velocity = robot::Vector3::Zero(), position = robot::Vector3::Zero(), rpy = robot::Vector3::Zero();
};

/// What an observer is handed of one tick.
struct Tick {
  long index = 0;
  double dt = 0.001;                        ///< the control period (s)
  const wbc::TickRecord* record = nullptr;  ///< the controller's account: mode, estimate, plan, command
  const sim::GroundTruth* truth = nullptr;  ///< the simulation's ground truth (nullptr on hardware)
  const TickTiming* timing = nullptr;       ///< wall-clock timing (nullptr in simulation)
  BaseMotion estimated;                     ///< the base by the controller's estimate
  BaseMotion motion;                        ///< the base by the ground truth in a simulation, else the estimate
};

/// Listens to the ticks of a run, in the loop's thread. onTick returns false to end the run after this
/// tick; the observers after it in the list do not see that tick.
class TickObserver {
 public:
  virtual ~TickObserver() = default;
  virtual bool onTick(const Tick& tick) = 0;
};

/// The robot a run drives, with what the run knows of it beyond the controller's view.
class RunTarget {
 public:
  virtual ~RunTarget() = default;
  virtual robot::RobotInterface& robot() = 0;
  /// The ground truth of a simulation; nullptr on hardware.
  virtual const sim::GroundTruth* truth() const { return nullptr; }
  /// Waits until tick k is due. Real time: an absolute sleep, returns the tick's timing (its `end`
  /// filled in afterTick); simulation: returns nullptr at once (send() advances the physics).
  virtual const TickTiming* waitForTick(long k) {
    (void)k;
    return nullptr;
  }
  /// After tick k's read-compute-send: the link's health (throws to end the run), the schedule.
  virtual void afterTick(long k) { (void)k; }
};

/// How a loop ended.
struct LoopResult {
  long ticks = 0;       ///< ticks run (the last one included)
  bool stopped = false; ///< an observer ended it (a fall, the damping mode)
  std::string error;    ///< an exception's message (a stop request: "interrupted at t = ... s"), else empty
};

/// Runs up to `ticks` control ticks: wait for the tick, stop if asked (`stop` set), step the controller
/// against the target's robot, let the target check itself, hand the tick to the observers in order. An
/// exception ends the loop; its message is returned, so that the caller completes its files.
LoopResult runTicks(wbc::Controller& controller, RunTarget& target, long ticks,
                    const std::vector<TickObserver*>& observers, const std::atomic<bool>* stop);

}  // namespace experiments
