// `mcswarm list`: every extension point, its implementations, and their parameters with defaults.
//
// One table, `extension_points()`, is the whole content: to add an implementation, add a row; to add
// an extension point, add an entry. Defaults are read from default-constructed settings structs, so
// what is printed is what a run would use. Parameter names are the config keys under the extension
// point's section (e.g. radio.link.pdr_max).
#include <string>
#include <vector>

#include <fmt/core.h>
#include <fmt/format.h>

#include "command.hpp"
#include "mcswarm/app/cohesion_policy.hpp"
#include "mcswarm/radio/link_model.hpp"
#include "mcswarm/radio/mac_protocol.hpp"

namespace mcswarm::cli {
namespace {

struct Parameter {
  std::string setting;  ///< "key = default unit"
  std::string meaning;
};

struct Implementation {
  std::string name;
  std::string description;
  std::vector<Parameter> parameters;
};

struct ExtensionPoint {
  std::string title;
  std::string config_key;  ///< the key that selects the implementation
  std::vector<Implementation> implementations;
};

// One row per default buffer, in priority order.
std::vector<Parameter> buffer_rows(const std::vector<BufferSettings>& buffers) {
  std::vector<Parameter> rows;
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    const BufferSettings& b = buffers[i];
    rows.push_back({fmt::format("buffers[{}] = {}", i, b.name),
                    fmt::format("{}, ttl_ticks {}, target_acks {}{}", b.criticality == Criticality::kHi ? "hi" : "lo",
                                b.ttl ? fmt::format("{}", b.ttl->count()) : "never", b.target_acks,
                                i == 0 ? " (first = highest priority)" : "")});
  }
  return rows;
}

std::vector<ExtensionPoint> extension_points() {
  const PaperLinkModel paper;
  const UnitDiscLink disc;
  const MixedCriticalitySettings mixed;
  const NaiveBroadcastSettings naive;
  std::vector<Parameter> mixed_parameters{
      {fmt::format("switch_threshold_a = {}", mixed.threshold_a), "switch to HI when failed > a + b * busy"},
      {fmt::format("switch_threshold_b = {}", mixed.threshold_b), "failures allowed per payload transmission"},
      {fmt::format("expiry = {}", to_string(mixed.expiry)), "when TTLs apply: hi-only (code) or always (paper)"},
      {"slot_table = one slot per node", "node i owns slot i of N; or one '0'/'1' string per node"}};
  for (Parameter& row : buffer_rows(mixed.buffers)) mixed_parameters.push_back(std::move(row));

  std::vector<Implementation> cohesion;
  for (const CohesionPolicyInfo& info : kCohesionPolicies) {
    std::vector<Parameter> parameters;
    if (info.parameters != "-") parameters.push_back({std::string(info.parameters), ""});
    cohesion.push_back({fmt::format("{} ({})", info.name, info.alias), std::string(info.description), parameters});
  }

  return {
      {"Link models", "radio.link.model",
       {
           {std::string(PaperLinkModel::kName),
            "the paper's: PDR = pdr_max / (1 + (k (d - d0))^2) for d >= d0, pdr_max below",
            {{fmt::format("pdr_max = {}", paper.pdr_max), "PDR up to d0, in (0, 1]"},
             {fmt::format("d0 = {} m", paper.d0), "distance where the fall-off starts"},
             {fmt::format("k = {} /m", 1.0 / paper.dropoff_factor), "fall-off; the paper sweeps 1/8, 1/4, 1/2, 1"},
             {fmt::format("dropoff_factor = {} m", paper.dropoff_factor), "= 1/k (the reference's name); give k or this"}}},
           {std::string(PerfectLink::kName), "every frame arrives, at any distance (PDR 1)", {}},
           {std::string(UnitDiscLink::kName),
            "PDR pdr up to range, 0 beyond",
            {{fmt::format("range = {} m", disc.range), "receivers at distance <= range hear the sender"},
             {fmt::format("pdr = {}", disc.pdr), "PDR inside the range, in (0, 1]"}}},
       }},
      {"MAC protocols", "radio.mac.protocol",
       {
           {std::string(MixedCriticalityMac::kName),
            "the paper's TDMA broadcast with delayed acks; switches to HI when transmissions keep failing",
            mixed_parameters},
           {std::string(NaiveBroadcastMac::kName),
            "the earlier paper's baseline: repeats + 1 copies, listen before talk, no acks, always LO",
            {{fmt::format("repeats = {}", naive.repeats), "extra copies of every message"},
             {fmt::format("buffers = {}", fmt::join(naive.buffers, ", ")), "names only; one FIFO"}}},
       }},
      {"Cohesion policies", "explorer.cohesion", std::move(cohesion)},
  };
}

void print_list() {
  bool first = true;
  for (const ExtensionPoint& point : extension_points()) {
    fmt::print("{}{} ({}):\n", first ? "" : "\n", point.title, point.config_key);
    first = false;
    for (const Implementation& impl : point.implementations) {
      fmt::print("  {:<20} {}\n", impl.name, impl.description);
      for (const Parameter& p : impl.parameters) {
        if (p.meaning.empty()) {
          fmt::print("  {:<20}   {}\n", "", p.setting);
        } else {
          fmt::print("  {:<20}   {:<34} {}\n", "", p.setting, p.meaning);
        }
      }
    }
  }
}

void add_list_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "list", "List every extension point (link models, MAC protocols, cohesion policies), its implementations, "
              "and their parameters with defaults.");
  command->callback(print_list);
}

}  // namespace
}  // namespace mcswarm::cli

MCSWARM_COMMAND(90, mcswarm::cli::add_list_command)
