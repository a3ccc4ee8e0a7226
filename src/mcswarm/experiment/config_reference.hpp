// The key table as documentation: every config key with its type, unit, default, range and
// meaning, and what is made from it (docs/config.md, `mcswarm list`).
//
// The table itself is declared once, in config_keys.cpp; the reader, the validation, the effective
// config (config.hpp), docs/config.md and `mcswarm list` all come from that one declaration.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mcswarm/experiment/config.hpp"

namespace mcswarm {

/// One row of the key table, in declaration order.
struct ConfigKeyInfo {
  enum class Kind : std::uint8_t {
    kSection,      ///< a table, e.g. [radio.link]
    kKey,          ///< a value
    kTableArray,   ///< an array of tables, e.g. [[radio.mac.buffers]]; its keys follow as path[].key
    kChoice,       ///< a selector key, e.g. radio.link.model; its alternatives follow
    kAlternative,  ///< one value of the selector before it; the keys that it reads follow
  };
  Kind kind = Kind::kKey;
  std::string path;                  ///< dotted key path; keys of array elements as "radio.mac.buffers[].name"
  std::string alternative;           ///< inside an alternative: `radio.link.model = "paper"`, else ""
  std::string type;                  ///< "float", "integer", "string", "\"a\" | \"b\"", "table", ...
  std::string unit;                  ///< "m", "1/m", "s", "ticks", "" for none
  std::string range;                 ///< "> 0", "in [0, 1]", "required", "" for any
  std::string default_value;         ///< as TOML
  std::string description;           ///< one line
  std::string paper_note;            ///< where the paper's text says something other than the code
  std::string title;                 ///< kChoice: the extension point's name in `mcswarm list`, or ""
  std::string value;                 ///< kAlternative: the selector value that selects it
  std::vector<std::string> aliases;  ///< kAlternative: other accepted values
};

/// Every row of the key table.
[[nodiscard]] const std::vector<ConfigKeyInfo>& config_key_table();

/// docs/config.md: the reference of every key, generated from the table (`mcswarm config docs`).
[[nodiscard]] std::string config_reference_markdown();

/// `mcswarm list`: every extension point (link models, MAC protocols, cohesion policies, the node
/// layouts of `mcswarm radio`), its alternatives, and for each the values of its keys that a run of
/// `source` would use if it were selected (the selected one is marked).
[[nodiscard]] std::string extension_list_text(const ConfigSource& source);

}  // namespace mcswarm
