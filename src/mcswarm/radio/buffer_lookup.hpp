// Finding a MAC buffer by name: what every MAC protocol's `buffer_id` does, in one place.
//
// The application names buffers ("position", "coverage"); each MAC keeps them in a vector in
// priority order, and BufferId is the index. An unknown name is an Error listing the known ones,
// so that a config or a controller that names a buffer the MAC lacks says which names exist.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "mcswarm/core/error.hpp"
#include "mcswarm/radio/frame.hpp"

namespace mcswarm {

/// The index of the element of `buffers` whose name (`name_of(element)`) is `name`.
template <class Buffers, class NameOf>
BufferId find_buffer(const Buffers& buffers, std::string_view name, NameOf name_of) {
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    if (std::string_view(name_of(buffers[i])) == name) return BufferId(static_cast<BufferId::rep_type>(i));
  }
  std::string known;
  for (const auto& buffer : buffers) {
    if (!known.empty()) known += ", ";
    known += name_of(buffer);
  }
  fail("unknown MAC buffer \"{}\" (buffers: {})", name, known);
}

/// The number of messages waiting in all `buffers` (each with a `queue`).
template <class Buffers>
std::size_t queued_in(const Buffers& buffers) {
  std::size_t total = 0;
  for (const auto& buffer : buffers) total += buffer.queue.size();
  return total;
}

}  // namespace mcswarm
