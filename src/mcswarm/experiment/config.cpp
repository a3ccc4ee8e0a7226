#include "mcswarm/experiment/config.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <system_error>

#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/config_keys.hpp"
#include "mcswarm/experiment/toml_reader.hpp"
#include "mcswarm/experiment/toml_writer.hpp"

namespace mcswarm {
namespace {

// The source's text with its overrides and then the run's assignments merged in.
std::unique_ptr<ConfigDocument> open_document(const ConfigSource& source, std::span<const Assignment> run_assignments) {
  auto document = std::make_unique<ConfigDocument>(source.text, source.name);
  for (const Override& override : source.overrides) {
    document->set(override.key, override.value_text,
                  override.origin.empty() ? fmt::format("override {}={}", override.key, abbreviated(override.value_text))
                                          : override.origin);
  }
  for (const Assignment& assignment : run_assignments) {
    document->set(assignment.key, toml_literal(assignment.value),
                  fmt::format("sweep value {}={}", assignment.key, display_text(assignment.value)));
  }
  return document;
}

// The three steps of a strict read (toml_reader.hpp), then the command's own checks, if any.
ExperimentConfig read_document(ConfigDocument& document,
                               const std::function<void(const ExperimentConfig&)>& command_checks = {}) {
  ExperimentConfig config;
  TomlReader root(document, document.root(), "");
  config_schema::read_members(root, config_schema_root(), config);
  check_unknown_keys(document);
  check_settings(config, document);
  if (command_checks) check_located(document, [&] { command_checks(config); });
  return config;
}

}  // namespace

ConfigSource builtin_config_source() { return {std::string(builtin_config_text()), "<built-in paper.toml>", {}}; }

ConfigSource read_config_file(const std::string& path) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) fail("cannot read config file '{}': no such file", path);
  if (std::filesystem::is_directory(status)) fail("cannot read config file '{}': it is a directory", path);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot read config file '{}'", path);
  // Read in blocks until more than allowed has been read, so that an endless or huge file is refused
  // at once and a config costs memory for its own few kilobytes only (not for the limit, all run long).
  std::string text;
  std::array<char, 4096> block{};
  while (text.size() <= kMaxConfigBytes && in) {
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    text.append(block.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) fail("cannot read config file '{}': read error", path);
  if (text.size() > kMaxConfigBytes) {
    fail("config file '{}' is larger than {} bytes (a config is a few kilobytes)", path, kMaxConfigBytes);
  }
  return {std::move(text), path, {}};
}

ExperimentConfig parse_config(const ConfigSource& source, std::span<const Assignment> run_assignments) {
  return read_document(*open_document(source, run_assignments));
}

ExperimentConfig parse_config(const ConfigSource& source, const std::function<void(const ExperimentConfig&)>& command_checks) {
  return read_document(*open_document(source, {}), command_checks);
}

std::string effective_config_text(const ConfigSource& source, std::span<const Assignment> run_assignments) {
  const ExperimentConfig config = parse_config(source, run_assignments);
  TomlWriter out;
  config_schema::write_members(out, run_schema(), config);
  return out.text();
}

std::string config_show_text(const ConfigSource& source) {
  const ExperimentConfig config = parse_config(source);
  TomlWriter out;
  config_schema::write_members(out, config_schema_root(), config);
  std::string sources = open_document(source, {})->describe_sources();
  for (char& c : sources) {
    if (static_cast<unsigned char>(c) < ' ') c = ' ';  // a comment ends at a newline
  }
  return fmt::format(
      "# The effective config of {}: every key with the value a run uses, defaults filled in\n"
      "# (mcswarm config show; docs/config.md describes each key).\n\n{}",
      sources, out.text());
}

std::string resolved_config_text(const ConfigSource& source) {
  std::ostringstream out;
  out << open_document(source, {})->root();
  return out.str();
}

Override parse_assignment(std::string_view text, std::string_view flag) {
  const auto equals = text.find('=');
  if (equals == std::string_view::npos || equals == 0) {
    fail("{} {}: expected key.path=value, e.g. {} radio.link.k=0.5", flag, abbreviated(text), flag);
  }
  return {std::string(text.substr(0, equals)), std::string(text.substr(equals + 1)),
          fmt::format("{} {}", flag, abbreviated(text))};
}

Assignment parse_scalar_assignment(std::string_view text) {
  const auto equals = text.find('=');
  if (equals == std::string_view::npos || equals == 0) {
    fail("'{}' is not an assignment: expected key.path=value, e.g. radio.link.k=0.5", abbreviated(text));
  }
  std::string key(text.substr(0, equals));
  const std::string_view value_text = text.substr(equals + 1);
  toml::table parsed;
  try {
    parsed = parse_toml(fmt::format("value = {}", value_text));
  } catch (const toml::parse_error&) {
    return {std::move(key), std::string(value_text)};  // a bare word: a string
  }
  const toml::node& node = *parsed.get("value");
  if (const auto* b = node.as_boolean()) return {std::move(key), b->get()};
  if (const auto* i = node.as_integer()) return {std::move(key), i->get()};
  if (const auto* f = node.as_floating_point()) return {std::move(key), f->get()};
  if (const auto* str = node.as_string()) return {std::move(key), str->get()};
  fail("'{}': only a boolean, a number or a string can be compared", abbreviated(text));
}

}  // namespace mcswarm
