// docs/config.md and `mcswarm list`, both made from the key table's rows (config_reference.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/config_keys.hpp"
#include "mcswarm/experiment/config_reference.hpp"
#include "mcswarm/experiment/toml_writer.hpp"

namespace mcswarm {
namespace {

using Kind = ConfigKeyInfo::Kind;

// The table a row's key is in: "radio.link" for "radio.link.k", "radio.mac.buffers[]" for
// "radio.mac.buffers[].name", "" at the top.
std::string parent_of(const std::string& path) {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? std::string() : path.substr(0, dot);
}

std::string name_of(const std::string& path) {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

// A table cell: '|' would end it.
std::string cell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string code(std::string_view text) { return text.empty() ? std::string() : fmt::format("`{}`", cell(text)); }

std::string meaning(const ConfigKeyInfo& row) {
  if (row.paper_note.empty()) return cell(row.description);
  return cell(fmt::format("{}. *Paper:* {}", row.description, row.paper_note));
}

// One table of the reference: the heading's rows (a section or an array of tables), by path and
// the alternative it belongs to.
struct DocTable {
  const ConfigKeyInfo* row;
  std::string keys_parent;  // the parent path of the table's keys
};

void key_table(std::string& out, const std::vector<const ConfigKeyInfo*>& rows) {
  if (rows.empty()) {
    out += "No keys.\n\n";
    return;
  }
  out += "| key | type | default | allowed | unit | meaning |\n|---|---|---|---|---|---|\n";
  for (const ConfigKeyInfo* row : rows) {
    const bool table_array = row->kind == Kind::kTableArray;
    out += fmt::format("| {} | {} | {} | {} | {} | {} |\n", code(name_of(row->path)), cell(row->type),
                       table_array ? std::string("see below") : code(row->default_value), cell(row->range),
                       cell(row->unit), meaning(*row));
  }
  out += "\n";
}

void document_table(std::string& out, const std::vector<ConfigKeyInfo>& rows, const DocTable& table) {
  const ConfigKeyInfo& head = *table.row;
  const bool array = head.kind == Kind::kTableArray;
  out += fmt::format("## `{}{}{}`", array ? "[[" : "[", head.path, array ? "]]" : "]");
  if (!head.alternative.empty()) out += fmt::format(" with `{}`", head.alternative);
  out += "\n\n";
  out += fmt::format("{}{}.\n\n", static_cast<char>(std::toupper(static_cast<unsigned char>(head.description.front()))),
                     head.description.substr(1));
  if (array) {
    out += fmt::format("Allowed: {}. Default:\n\n```toml\n{} = {}\n```\n\n", head.range, name_of(head.path),
                       head.default_value);
  }

  // The keys every alternative reads, then each choice's alternatives with their own keys.
  std::vector<const ConfigKeyInfo*> common;
  for (const ConfigKeyInfo& row : rows) {
    if (row.kind != Kind::kAlternative && row.kind != Kind::kSection && parent_of(row.path) == table.keys_parent &&
        row.alternative == head.alternative) {
      common.push_back(&row);
    }
  }
  key_table(out, common);
  for (const ConfigKeyInfo* choice : common) {
    if (choice->kind != Kind::kChoice) continue;
    for (const ConfigKeyInfo& alternative : rows) {
      if (alternative.kind != Kind::kAlternative || alternative.path != choice->path) continue;
      out += fmt::format("### `{} = \"{}\"`", name_of(choice->path), alternative.value);
      if (!alternative.aliases.empty()) out += fmt::format(" (or `{}`)", fmt::join(alternative.aliases, "`, `"));
      out += fmt::format(": {}\n\n", alternative.description);
      std::vector<const ConfigKeyInfo*> keys;
      for (const ConfigKeyInfo& row : rows) {
        if (row.kind != Kind::kAlternative && row.kind != Kind::kSection && parent_of(row.path) == table.keys_parent &&
            row.alternative == alternative.alternative) {
          keys.push_back(&row);
        }
      }
      key_table(out, keys);
    }
  }
}

constexpr std::string_view kIntroduction = R"(# Config reference

<!-- Generated from the key table (src/mcswarm/experiment/config_keys.cpp) by `mcswarm config docs`;
     do not edit by hand: run `make docs`. A test checks that this file is up to date. -->

An experiment is one TOML file. Every key has a default, and the defaults are the paper's
experiment as the reference code runs it; `configs/paper.toml` adds the paper's study (the sweep)
and is compiled into the program, so `mcswarm run`, `sweep` and `reproduce` use it when no
`--config` is given. A file only needs the keys it changes. `mcswarm config show [--config F]
[--set ...]` prints the effective config: every key with the value a run would use.

Reading is strict. An unknown key, a value of the wrong type or out of range stops the program with
where the value came from (the file and line, or the flag that gave it), the key path and what is
allowed:

```
configs/mine.toml:14: radio.link.k: -1 is out of range: must be > 0
--set radio.link.k=-1: radio.link.k: -1 is out of range: must be > 0
configs/mine.toml:3: unknown key 'experiment.durration_s' (did you mean 'duration_s'?); valid keys in [experiment]: duration_s, seed
```

Any key can be overridden from the command line with `--set key.path=VALUE`, where VALUE is any
TOML value (`0.5`, `"text"`, `[1, 2]`, `{name = "x"}`; a bare word such as `mixed` is a string),
and any key outside an array of tables can be a sweep axis (`[[sweep.axes]]`); both go through the
same checks.

**Choices.** `radio.link.model`, `radio.mac.protocol` and `explorer.cohesion` select an
alternative, and each alternative has its own keys in the same table. The selected alternative's
keys are read; the keys of the others are accepted and ignored, so one file can switch or sweep
between alternatives (`--set radio.link.model=perfect`, `--set explorer.cohesion=none`). A key that
no alternative has is still an error. `mcswarm list` shows every alternative with the values it
would use.

**Limits.** So that no config can ask for more than a machine has, a config file is at most
{max_bytes} bytes and nested at most {max_nesting} levels deep; a sweep has at most {max_axes} axes
and {max_runs} runs; integers that do not fit their key are refused, not wrapped; numbers must be
finite. The ranges below bound every size and count (robots, arena, obstacles, buffers, duration),
so the memory a run reserves from its config is bounded (src/mcswarm/experiment/config_limits.hpp).

)";

}  // namespace

std::string config_reference_markdown() {
  const std::vector<ConfigKeyInfo>& rows = config_key_table();
  std::string out(kIntroduction);
  for (const auto& [field, value] : {std::pair{"{max_bytes}", kMaxConfigBytes}, std::pair{"{max_nesting}", kMaxConfigNesting},
                                     std::pair{"{max_axes}", kMaxSweepAxes}, std::pair{"{max_runs}", kMaxSweepRuns}}) {
    out.replace(out.find(field), std::string_view(field).size(), std::to_string(value));
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ConfigKeyInfo& row = rows[i];
    if (row.kind == Kind::kSection) {
      // A table holding only tables ([radio]) gets no heading of its own.
      if (i + 1 < rows.size() && rows[i + 1].kind == Kind::kSection) continue;
      document_table(out, rows, {&row, row.path});
    } else if (row.kind == Kind::kTableArray) {
      document_table(out, rows, {&row, row.path + "[]"});
    }
  }
  while (out.size() >= 2 && out[out.size() - 1] == '\n' && out[out.size() - 2] == '\n') out.pop_back();
  return out;
}

std::string extension_list_text(const ConfigSource& source) {
  const std::vector<ConfigKeyInfo>& rows = config_key_table();
  TomlWriter current;  // the config as given, which must be valid
  config_schema::write_members(current, config_schema_root(), parse_config(source));
  std::string out;
  for (const ConfigKeyInfo& choice : rows) {
    if (choice.kind != Kind::kChoice || choice.title.empty()) continue;
    if (!out.empty()) out += "\n";
    out += fmt::format("{} ({}):\n", choice.title, choice.path);
    const std::string selected = current.find(choice.path).value_or("");
    for (const ConfigKeyInfo& alternative : rows) {
      if (alternative.kind != Kind::kAlternative || alternative.path != choice.path) continue;
      const bool is_selected = selected == toml_literal(SweepValue{alternative.value});
      std::string name = alternative.value;
      if (!alternative.aliases.empty()) name += fmt::format(" ({})", fmt::join(alternative.aliases, ", "));
      out += fmt::format("{} {:<20} {}{}\n", is_selected ? "*" : " ", name, alternative.description,
                         is_selected ? "  [selected]" : "");
      // What a run would use with this alternative selected: the config with the selector set.
      ConfigSource with_alternative = source;
      with_alternative.overrides.emplace_back(choice.path, toml_literal(SweepValue{alternative.value}),
                                              fmt::format("mcswarm list: {} = \"{}\"", choice.path, alternative.value));
      TomlWriter writer;
      try {
        config_schema::write_members(writer, config_schema_root(), parse_config(with_alternative));
      } catch (const Error& e) {
        out += fmt::format("      (cannot be selected with this config: {})\n", e.what());
        continue;
      }
      for (const ConfigKeyInfo& key : rows) {
        if (key.alternative != alternative.alternative || key.kind == Kind::kAlternative ||
            parent_of(key.path) != parent_of(choice.path)) {
          continue;
        }
        const auto value = writer.find(key.path);
        if (!value) continue;  // of two keys for one value (k, dropoff_factor) only one is written
        std::string setting = fmt::format("{} = {}", name_of(key.path), *value);
        if (!key.unit.empty()) setting += " " + key.unit;
        out += fmt::format("      {:<36} {}\n", setting, key.description);
      }
    }
  }
  return out;
}

}  // namespace mcswarm
