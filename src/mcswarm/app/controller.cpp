#include "mcswarm/app/controller.hpp"

#include <cmath>

#include "mcswarm/core/error.hpp"

namespace mcswarm {

void OutgoingMessages::push(BufferId buffer, const Payload& payload) {
  if (count_ == kCapacity) fail("a control step queued more than {} messages", kCapacity);
  items_[count_++] = {buffer, payload, true};
}

void check_control_output(const ControlOutput& output, NodeId robot, Tick now, const PiPuckSpec& spec,
                          const MacProtocol& mac) {
  const auto within_limit = [&](double speed) { return std::isfinite(speed) && std::fabs(speed) <= spec.max_wheel_speed; };
  if (!within_limit(output.wheels.left) || !within_limit(output.wheels.right)) {
    fail("controller of node{} at tick {}: wheel speeds ({}, {}) m/s are not finite numbers within +-{} m/s",
         robot.value(), now.count(), output.wheels.left, output.wheels.right, spec.max_wheel_speed);
  }
  for (const OutgoingMessage& message : output.messages) {
    if (message.buffer.index() >= mac.buffer_count()) {
      fail("controller of node{} at tick {}: message for MAC buffer {}, but the MAC has buffers 0..{}", robot.value(),
           now.count(), message.buffer.index(), mac.buffer_count() - 1);
    }
    if (message.payload.empty()) {
      fail("controller of node{} at tick {}: an empty payload cannot be queued (empty frames are the MAC's no-ops)",
           robot.value(), now.count());
    }
  }
}

}  // namespace mcswarm
