// hello_swarm: a narrated tour of libmcswarm in one small program.
//
// Ten Pi-Pucks explore arena 1 for two simulated minutes over the paper's mixed-criticality radio,
// with the mixed-criticality cohesion policy, and we print what the swarm knows every 10 s.
// Build: it is built with the project (build/release/examples/hello_swarm).
#include <fmt/format.h>

#include "mcswarm/sim/simulation.hpp"

int main() {
  using namespace mcswarm;

  // 1. Settings. The defaults are the paper's experiment as the reference code runs it: the
  //    reference arena generator, 10 robots, PDR = 0.95 / (1 + (k (d - 0.5))^2), the two HI buffers
  //    (position with a 0.8 s TTL, coverage without), and the explorer's weights. We pick a
  //    harsh radio (k = 1: the PDR halves 1.5 m away) so the MAC has reason to go to HI.
  SimulationSettings settings;
  settings.seed = 1;                                      // arena 1, and every random stream
  settings.link = LinkModel{PaperLinkModel::with_k(1.0)}; // k = 1 / m
  settings.cohesion = MixedCriticalityCohesion{};         // cohesion only after the MAC was in HI
  settings.duration = seconds_to_ticks(120);

  // 2. A Simulation holds the fixed description (the generated arena, its collision scene) and the
  //    state (bodies, MACs, controllers, metrics). Nothing is random beyond the seed: run this twice
  //    and the output is the same, byte for byte.
  Simulation simulation(settings);
  fmt::print("arena {}: {} robots, {} obstacles\n", settings.seed, simulation.spec().robot_count(),
             simulation.spec().arena.obstacles.size());

  // 3. Step it. One step is one 10 ms TDMA slot: MACs act, robots move, the medium delivers, then
  //    each robot senses and its controller decides. Metrics are sampled every whole second.
  while (simulation.now() < Tick(settings.duration.count())) {
    simulation.step();
    if (simulation.now().count() % (10 * kTicksPerSecond) != 0) continue;
    const SecondSample& sample = simulation.series().back();
    fmt::print("t = {:5.0f} s   coverage {:.3f}   union of free cells {:.3f}   robots in HI {:.0f}%\n",
               sample.time_s, sample.coverage, sample.coverage_union, 100.0 * sample.hi_fraction);
  }

  // 4. Everything is inspectable: here, what node0's MAC did over the run.
  const MacCounters& mac = simulation.state().macs[0].counters();
  fmt::print("node0: {} payload frames sent ({} retransmissions), {} confirmed, {} expired, {} switches to HI\n",
             mac.payload_frames_sent, mac.retransmissions, mac.messages_confirmed, mac.messages_expired,
             mac.switches_to_hi);
}
