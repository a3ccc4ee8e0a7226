// Which program made a result, and which behaviour its results have.
//
// Two numbers with different jobs:
//   - kBehaviourVersion says what results the simulation gives. It is part of every run's identity
//     in a result store (with the run's effective config), so runs made by two behaviours are never
//     taken for one another: a sweep refuses to add runs of a new behaviour to a study of an older
//     one unless asked (`--allow-mixed-versions`). It is bumped by hand, in the same commit, whenever
//     a change of the code changes results on purpose; the golden fingerprints
//     (tests/sim/golden_fingerprint_test.cpp) fail on any change of behaviour and say so.
//   - program_version() says which build made a result: `git describe --always --dirty` of the
//     source tree at build time (regenerated when HEAD or the working tree changes), or the CMake
//     project version when the sources are not a git checkout. The store records it with every run
//     for people tracing a result back; it is not part of any identity, so rebuilding or committing
//     without a change of behaviour does not make a study incompatible.
#pragma once

#include <string_view>

namespace mcswarm {

/// The version of the simulation's behaviour (see the header comment). Bump it when results change.
inline constexpr int kBehaviourVersion = 2;

/// The build's version: `git describe --always --dirty` at build time, e.g. "45ebea8-dirty", or the
/// project version ("0.1.0") outside a git checkout.
[[nodiscard]] std::string_view program_version();

}  // namespace mcswarm
