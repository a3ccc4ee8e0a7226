// The building blocks of the key table (config_keys.cpp): how a declared key is read, written back,
// documented and, when it belongs to an alternative that is not selected, discarded.
//
// A table of the config is a list of `Member<Owner>`s, each bound to the part of the settings it
// fills (`Owner` is the struct the table is read into). The kinds of member:
//
//   key(name, access, codec, about)        one value: a number, an integer, ticks, a string, a name
//   section(name, about, access, members)  a sub-table ([radio.link])
//   part(access, members)                  more keys of the same table, read into another struct
//   table_array(name, ..., members)        an array of tables ([[radio.mac.buffers]])
//   choice(selector, ..., alternatives)    a selector key (`model = "paper"`) and, per alternative,
//                                          the keys that alternative reads
//
// A choice reads the selected alternative's keys and marks the keys of the other alternatives
// read without reading them, so one file (or a sweep) can switch between alternatives; a key no
// alternative declares is still an unknown key. `config show` and the effective config text print
// only the selected alternative's keys.
//
// Codecs say how one value looks in TOML: `read` fills the destination if the key is present
// (checking type and range), `literal` writes the canonical TOML, `type` and `range` document it.
//
// Internal to the config implementation (it includes toml++).
#pragma once

#include <fmt/format.h>

#include <concepts>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/closest_match.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/experiment/config_reference.hpp"
#include "mcswarm/experiment/toml_reader.hpp"
#include "mcswarm/experiment/toml_writer.hpp"
#include "mcswarm/radio/link_model.hpp"

namespace mcswarm::config_schema {

// -------------------------------------------------------------------------------- documentation

/// What a key means: its unit ("" if none), one line of description, and where the paper's text
/// says something other than the code the default follows.
struct About {
  std::string_view unit;
  std::string_view description;
  std::string_view paper_note = {};
};

/// Collects the key table's rows in declaration order (docs/config.md, `mcswarm list`, hints).
struct DocBuilder {
  std::vector<ConfigKeyInfo> rows;
  std::string prefix;       ///< the current table's path with a trailing '.', "" at the top
  std::string alternative;  ///< inside an alternative: `radio.link.model = "paper"`

  [[nodiscard]] std::string path(std::string_view name) const { return prefix + std::string(name); }
  /// Appends a row of `kind` at `path`, in the current alternative, for the caller to fill in.
  ConfigKeyInfo& add(ConfigKeyInfo::Kind kind, std::string row_path) {
    ConfigKeyInfo& row = rows.emplace_back();
    row.kind = kind;
    row.path = std::move(row_path);
    row.alternative = alternative;
    return row;
  }
};

// ------------------------------------------------------------------------------------- access

/// Where a member's value lives in its owner: a data member (of the owner or a base) or a function.
template <class Owner, class T>
class Access {
 public:
  template <class Base>
    requires std::is_base_of_v<Base, Owner>
  Access(T Base::*member)  // NOLINT(google-explicit-constructor): declarations pass member pointers
      : get_([member](Owner& owner) -> T& { return owner.*member; }) {}
  template <class F>
    requires(!std::is_member_pointer_v<F> && std::is_invocable_r_v<T&, F, Owner&>)
  Access(F get)  // NOLINT(google-explicit-constructor)
      : get_(std::move(get)) {}

  T& operator()(Owner& owner) const { return get_(owner); }
  // Writing and documenting only read; the one accessor serves both.
  const T& operator()(const Owner& owner) const { return get_(const_cast<Owner&>(owner)); }

 private:
  std::function<T&(Owner&)> get_;
};

/// The owner itself (a section whose keys fill the struct it is read into).
template <class Owner>
Owner& itself(Owner& owner) {
  return owner;
}

// -------------------------------------------------------------------------------------- members

template <class Owner>
class Member {
 public:
  virtual ~Member() = default;
  /// Reads this member's key(s) from `table` into `owner`; absent keys leave `owner` alone.
  virtual void read(TomlReader& table, Owner& owner) const = 0;
  /// Marks this member's key(s) in `table` read without reading them (an alternative not selected).
  virtual void discard(TomlReader& table) const = 0;
  /// Writes the member's value(s) in canonical form.
  virtual void write(TomlWriter& out, const Owner& owner) const = 0;
  /// Appends the member's rows; `defaults` is a default-constructed owner.
  virtual void document(DocBuilder& docs, const Owner& defaults) const = 0;
  /// The keys this member may occupy in its table.
  virtual void names(std::vector<std::string_view>& out) const = 0;
};

template <class Owner>
using MemberPtr = std::shared_ptr<const Member<Owner>>;
template <class Owner>
using Members = std::vector<MemberPtr<Owner>>;

template <class Owner>
void declare_members(TomlReader& table, const Members<Owner>& members) {
  std::vector<std::string_view> names;
  for (const auto& member : members) member->names(names);
  table.declare(names);
}

template <class Owner>
void read_members(TomlReader& table, const Members<Owner>& members, Owner& owner) {
  declare_members(table, members);
  for (const auto& member : members) member->read(table, owner);
}

template <class Owner>
void discard_members(TomlReader& table, const Members<Owner>& members) {
  declare_members(table, members);
  for (const auto& member : members) member->discard(table);
}

template <class Owner>
void write_members(TomlWriter& out, const Members<Owner>& members, const Owner& owner) {
  for (const auto& member : members) member->write(out, owner);
}

template <class Owner>
void document_members(DocBuilder& docs, const Members<Owner>& members, const Owner& defaults) {
  for (const auto& member : members) member->document(docs, defaults);
}

/// The sub-table `name` of `table`, if it is one, for discarding (never fails).
inline std::optional<TomlReader> table_if_present(TomlReader& table, std::string_view name) {
  table.consume(name);
  const toml::node* node = table.table().get(name);
  if (node == nullptr || !node->is_table()) return std::nullopt;
  return TomlReader(table.document(), *node->as_table(), table.path_of(name));
}

// --------------------------------------------------------------------------------------- codecs

/// A float with a range.
struct Real {
  using Value = double;
  NumberRange range;
  void read(TomlReader& table, std::string_view key, double& out) const {
    if (const auto value = table.number(key, range)) out = *value;
  }
  [[nodiscard]] std::string literal(double value) const { return toml_literal(SweepValue{value}); }
  [[nodiscard]] std::string type() const { return "float"; }
  [[nodiscard]] std::string range_text() const { return range.text(); }
};

/// An integer of type Int with a range inside Int's.
template <class Int>
struct Integer {
  using Value = Int;
  NumberRange range;
  void read(TomlReader& table, std::string_view key, Int& out) const {
    if (const auto value = table.integer(key, range)) out = static_cast<Int>(*value);
  }
  [[nodiscard]] std::string literal(Int value) const { return fmt::format("{}", value); }
  [[nodiscard]] std::string type() const { return "integer"; }
  [[nodiscard]] std::string range_text() const { return range.text(); }
};

/// A number of ticks (10 ms each), written as an integer.
struct TickCount {
  using Value = Ticks;
  NumberRange range;
  void read(TomlReader& table, std::string_view key, Ticks& out) const {
    if (const auto value = table.integer(key, range)) out = Ticks(*value);
  }
  [[nodiscard]] std::string literal(Ticks value) const { return fmt::format("{}", value.count()); }
  [[nodiscard]] std::string type() const { return "integer"; }
  [[nodiscard]] std::string range_text() const { return range.text(); }
};

/// A duration held in ticks, written as whole seconds.
struct WholeSeconds {
  using Value = Ticks;
  NumberRange range;
  void read(TomlReader& table, std::string_view key, Ticks& out) const {
    if (const auto value = table.integer(key, range)) out = seconds_to_ticks(*value);
  }
  [[nodiscard]] std::string literal(Ticks value) const { return fmt::format("{}", value.count() / kTicksPerSecond); }
  [[nodiscard]] std::string type() const { return "integer"; }
  [[nodiscard]] std::string range_text() const { return range.text(); }
};

/// A string of at most `max_length` bytes; `required` ones must be given (no default).
struct Text {
  using Value = std::string;
  std::size_t max_length = 256;
  bool required = false;
  void read(TomlReader& table, std::string_view key, std::string& out) const {
    if (required && !table.has(key)) table.fail_at(key, "is required (there is no default)");
    if (auto value = table.string(key)) {
      if (value->empty()) table.fail_at(key, "must not be empty");
      if (value->size() > max_length) {
        table.fail_at(key, fmt::format("is {} characters long; at most {} are allowed", value->size(), max_length));
      }
      out = std::move(*value);
    }
  }
  [[nodiscard]] std::string literal(const std::string& value) const { return toml_literal(SweepValue{value}); }
  [[nodiscard]] std::string type() const { return "string"; }
  [[nodiscard]] std::string range_text() const { return required ? "required" : ""; }
};

/// One name of a closed set of names, e.g. "hi-only" | "always".
template <class Enum>
struct OneOf {
  using Value = Enum;
  std::vector<std::pair<std::string_view, Enum>> names;

  void read(TomlReader& table, std::string_view key, Enum& out) const {
    const auto text = table.string(key);
    if (!text) return;
    std::vector<std::string_view> valid;
    for (const auto& [name, value] : names) {
      if (name == *text) {
        out = value;
        return;
      }
      valid.push_back(name);
    }
    table.fail_at(key, fmt::format("'{}' is not one of: {}{}", *text, fmt::join(valid, ", "), did_you_mean(*text, valid)));
  }
  [[nodiscard]] std::string literal(Enum value) const {
    for (const auto& [name, candidate] : names) {
      if (candidate == value) return toml_literal(SweepValue{std::string(name)});
    }
    return "\"?\"";
  }
  [[nodiscard]] std::string type() const {
    std::vector<std::string> quoted;
    for (const auto& [name, value] : names) quoted.push_back(fmt::format("\"{}\"", name));
    return fmt::format("{}", fmt::join(quoted, " | "));
  }
  [[nodiscard]] std::string range_text() const { return ""; }
};

// ------------------------------------------------------------------------------ simple members

/// One key read by a codec.
template <class Owner, class Codec>
class Key final : public Member<Owner> {
 public:
  using Value = typename Codec::Value;
  Key(std::string_view name, Access<Owner, Value> access, Codec codec, About about)
      : name_(name), access_(std::move(access)), codec_(std::move(codec)), about_(about) {}

  void read(TomlReader& table, Owner& owner) const override { codec_.read(table, name_, access_(owner)); }
  void discard(TomlReader& table) const override { table.consume(name_); }
  void write(TomlWriter& out, const Owner& owner) const override { out.value(name_, codec_.literal(access_(owner))); }
  void document(DocBuilder& docs, const Owner& defaults) const override {
    ConfigKeyInfo& row = docs.add(ConfigKeyInfo::Kind::kKey, docs.path(name_));
    row.type = codec_.type();
    row.unit = std::string(about_.unit);
    row.range = codec_.range_text();
    if (!is_required()) row.default_value = codec_.literal(access_(defaults));
    row.description = std::string(about_.description);
    row.paper_note = std::string(about_.paper_note);
  }
  void names(std::vector<std::string_view>& out) const override { out.push_back(name_); }

 private:
  // A key that must be given has no default to document.
  [[nodiscard]] bool is_required() const {
    if constexpr (requires { codec_.required; }) {
      return codec_.required;
    } else {
      return false;
    }
  }

  std::string_view name_;
  Access<Owner, Value> access_;
  Codec codec_;
  About about_;
};

template <class Owner, class Codec>
MemberPtr<Owner> key(std::string_view name, Access<Owner, typename Codec::Value> access, Codec codec, About about) {
  return std::make_shared<Key<Owner, Codec>>(name, std::move(access), std::move(codec), about);
}

/// A sub-table `[prefix.name]` read into the part of the owner `access` names.
template <class Owner, class Sub>
class Section final : public Member<Owner> {
 public:
  Section(std::string_view name, std::string_view description, Access<Owner, Sub> access, Members<Sub> members)
      : name_(name), description_(description), access_(std::move(access)), members_(std::move(members)) {}

  void read(TomlReader& table, Owner& owner) const override {
    if (auto sub = table.section(name_)) read_members(*sub, members_, access_(owner));
  }
  void discard(TomlReader& table) const override {
    if (auto sub = table_if_present(table, name_)) discard_members(*sub, members_);
  }
  void write(TomlWriter& out, const Owner& owner) const override {
    write_members(out.table(name_), members_, access_(owner));
  }
  void document(DocBuilder& docs, const Owner& defaults) const override {
    ConfigKeyInfo& row = docs.add(ConfigKeyInfo::Kind::kSection, docs.path(name_));
    row.type = "table";
    row.description = std::string(description_);
    const std::string outer = docs.prefix;
    docs.prefix = docs.path(name_) + ".";
    document_members(docs, members_, access_(defaults));
    docs.prefix = outer;
  }
  void names(std::vector<std::string_view>& out) const override { out.push_back(name_); }

 private:
  std::string_view name_;
  std::string_view description_;
  Access<Owner, Sub> access_;
  Members<Sub> members_;
};

template <class Owner, class Sub>
MemberPtr<Owner> section(std::string_view name, std::string_view description, Access<Owner, Sub> access,
                         Members<Sub> members) {
  return std::make_shared<Section<Owner, Sub>>(name, description, std::move(access), std::move(members));
}

/// Keys of the same table that fill another part of the owner (e.g. [explorer] fills both the
/// explorer's settings and the cohesion policy).
template <class Owner, class Sub>
class Part final : public Member<Owner> {
 public:
  Part(Access<Owner, Sub> access, Members<Sub> members) : access_(std::move(access)), members_(std::move(members)) {}

  void read(TomlReader& table, Owner& owner) const override { read_members(table, members_, access_(owner)); }
  void discard(TomlReader& table) const override { discard_members(table, members_); }
  void write(TomlWriter& out, const Owner& owner) const override { write_members(out, members_, access_(owner)); }
  void document(DocBuilder& docs, const Owner& defaults) const override {
    document_members(docs, members_, access_(defaults));
  }
  void names(std::vector<std::string_view>& out) const override {
    for (const auto& member : members_) member->names(out);
  }

 private:
  Access<Owner, Sub> access_;
  Members<Sub> members_;
};

template <class Owner, class Sub>
MemberPtr<Owner> part(Access<Owner, Sub> access, Members<Sub> members) {
  return std::make_shared<Part<Owner, Sub>>(std::move(access), std::move(members));
}

/// An array of tables ([[name]]) of Elem, each read from a copy of `prototype`.
template <class Owner, class Elem>
class TableArray final : public Member<Owner> {
 public:
  TableArray(std::string_view name, std::string_view description, std::size_t max_count,
             Access<Owner, std::vector<Elem>> access, Elem prototype, Members<Elem> members)
      : name_(name),
        description_(description),
        max_count_(max_count),
        access_(std::move(access)),
        prototype_(std::move(prototype)),
        members_(std::move(members)) {}

  void read(TomlReader& table, Owner& owner) const override {
    if (!table.has(name_)) return;
    std::vector<Elem> elements;
    for (TomlReader& element_table : table.array_of_tables(name_, max_count_)) {
      Elem element = prototype_;
      read_members(element_table, members_, element);
      elements.push_back(std::move(element));
    }
    access_(owner) = std::move(elements);
  }
  void discard(TomlReader& table) const override {
    table.consume(name_);
    const toml::node* node = table.table().get(name_);
    const toml::array* array = node != nullptr ? node->as_array() : nullptr;
    if (array == nullptr) return;
    for (std::size_t i = 0; i < array->size(); ++i) {
      if (const toml::table* element = (*array)[i].as_table()) {
        table.document().mark_read(*element);
        TomlReader element_table(table.document(), *element, fmt::format("{}[{}]", table.path_of(name_), i));
        discard_members(element_table, members_);
      }
    }
  }
  void write(TomlWriter& out, const Owner& owner) const override {
    const std::vector<Elem>& elements = access_(owner);
    if (elements.empty()) out.empty_array(name_);
    for (const Elem& element : elements) write_members(out.array_element(name_), members_, element);
  }
  void document(DocBuilder& docs, const Owner& defaults) const override {
    TomlWriter values;
    write(values, defaults);
    ConfigKeyInfo& row = docs.add(ConfigKeyInfo::Kind::kTableArray, docs.path(name_));
    row.type = "array of tables";
    row.range = fmt::format("at most {} tables", max_count_);
    row.default_value = values.inline_entries().front().second;
    row.description = std::string(description_);
    const std::string outer = docs.prefix;
    docs.prefix = docs.path(name_) + "[].";
    document_members(docs, members_, prototype_);
    docs.prefix = outer;
  }
  void names(std::vector<std::string_view>& out) const override { out.push_back(name_); }

 private:
  std::string_view name_;
  std::string_view description_;
  std::size_t max_count_;
  Access<Owner, std::vector<Elem>> access_;
  Elem prototype_;
  Members<Elem> members_;
};

template <class Owner, class Elem>
MemberPtr<Owner> table_array(std::string_view name, std::string_view description, std::size_t max_count,
                             Access<Owner, std::vector<Elem>> access, Elem prototype, Members<Elem> members) {
  return std::make_shared<TableArray<Owner, Elem>>(name, description, max_count, std::move(access),
                                                   std::move(prototype), std::move(members));
}

/// Two keys for one value, where one is the reciprocal of the other (the link model's k and the
/// reference's dropoff_factor = 1/k): either may be given, not both. The canonical text uses the
/// first name when its value reads back to exactly the same stored value, else the second.
template <class Owner>
class Reciprocal final : public Member<Owner> {
 public:
  Reciprocal(std::string_view name, std::string_view stored_name, Access<Owner, double> stored, NumberRange range,
             About about, About stored_about)
      : name_(name),
        stored_name_(stored_name),
        stored_(std::move(stored)),
        range_(range),
        about_(about),
        stored_about_(stored_about) {}

  void read(TomlReader& table, Owner& owner) const override {
    if (table.has(name_) && table.has(stored_name_)) {
      table.fail_at(stored_name_, fmt::format("give either {} or {} (= 1/{}), not both", name_, stored_name_, name_));
    }
    if (const auto value = table.number(name_, range_)) {
      if (!std::isfinite(1.0 / *value)) table.fail_at(name_, fmt::format("{} is too small: 1/{} must be finite", *value, name_));
      stored_(owner) = 1.0 / *value;
    }
    if (const auto value = table.number(stored_name_, range_)) {
      if (!std::isfinite(1.0 / *value)) {
        table.fail_at(stored_name_, fmt::format("{} is too small: 1/{} must be finite", *value, stored_name_));
      }
      stored_(owner) = *value;
    }
  }
  void discard(TomlReader& table) const override {
    table.consume(name_);
    table.consume(stored_name_);
  }
  void write(TomlWriter& out, const Owner& owner) const override {
    const double stored = stored_(owner);
    const double value = 1.0 / stored;
    if (1.0 / value == stored) {
      out.value(name_, toml_literal(SweepValue{value}));
    } else {
      out.value(stored_name_, toml_literal(SweepValue{stored}));
    }
  }
  void document(DocBuilder& docs, const Owner& defaults) const override {
    const double stored = stored_(defaults);
    for (const auto& [name, about, value] :
         {std::tuple{name_, about_, 1.0 / stored}, std::tuple{stored_name_, stored_about_, stored}}) {
      ConfigKeyInfo& row = docs.add(ConfigKeyInfo::Kind::kKey, docs.path(name));
      row.type = "float";
      row.unit = std::string(about.unit);
      row.range = range_.text();
      row.default_value = toml_literal(SweepValue{value});
      row.description = std::string(about.description);
      row.paper_note = std::string(about.paper_note);
    }
  }
  void names(std::vector<std::string_view>& out) const override {
    out.push_back(name_);
    out.push_back(stored_name_);
  }

 private:
  std::string_view name_;
  std::string_view stored_name_;
  Access<Owner, double> stored_;
  NumberRange range_;
  About about_;
  About stored_about_;
};

template <class Owner>
MemberPtr<Owner> reciprocal(std::string_view name, std::string_view stored_name, Access<Owner, double> stored,
                            NumberRange range, About about, About stored_about) {
  return std::make_shared<Reciprocal<Owner>>(name, stored_name, std::move(stored), range, about, stored_about);
}

// --------------------------------------------------------------------------------------- choices

/// One alternative of a choice, over the settings `Holder` the choice fills.
template <class Holder>
class Alternative {
 public:
  Alternative(std::string_view name, std::vector<std::string_view> aliases, std::string_view description)
      : name_(name), aliases_(std::move(aliases)), description_(description) {}
  virtual ~Alternative() = default;

  [[nodiscard]] std::string_view name() const { return name_; }
  [[nodiscard]] const std::vector<std::string_view>& aliases() const { return aliases_; }
  [[nodiscard]] std::string_view description() const { return description_; }

  /// Whether `holder` currently is this alternative.
  [[nodiscard]] virtual bool holds(const Holder& holder) const = 0;
  /// Makes `holder` this alternative (keeping its values if it already is, else the defaults) and
  /// reads the alternative's keys into it.
  virtual void read(TomlReader& table, Holder& holder) const = 0;
  virtual void discard(TomlReader& table) const = 0;
  virtual void write(TomlWriter& out, const Holder& holder) const = 0;
  /// Rows for the alternative's keys; `defaults` is the holder's default.
  virtual void document(DocBuilder& docs, const Holder& defaults) const = 0;
  virtual void names(std::vector<std::string_view>& out) const = 0;

 private:
  std::string_view name_;
  std::vector<std::string_view> aliases_;
  std::string_view description_;
};

template <class Holder>
using AlternativePtr = std::shared_ptr<const Alternative<Holder>>;

/// The alternative T of a std::variant or of a class wrapping one (LinkModel).
template <class T, class... Ts>
const T* alternative_of(const std::variant<Ts...>& holder) {
  return std::get_if<T>(&holder);
}
template <class T>
const T* alternative_of(const LinkModel& holder) {
  return std::get_if<T>(&holder.alternative());
}

/// An alternative that is one type T of a variant-like holder, with its own keys and defaults.
template <class Holder, class T>
class VariantAlternative final : public Alternative<Holder> {
 public:
  VariantAlternative(std::string_view name, std::vector<std::string_view> aliases, std::string_view description,
                     T defaults, Members<T> members)
      : Alternative<Holder>(name, std::move(aliases), description),
        defaults_(std::move(defaults)),
        members_(std::move(members)) {}

  bool holds(const Holder& holder) const override { return alternative_of<T>(holder) != nullptr; }
  void read(TomlReader& table, Holder& holder) const override {
    const T* current = alternative_of<T>(holder);
    T value = current != nullptr ? *current : defaults_;
    read_members(table, members_, value);
    holder = std::move(value);
  }
  void discard(TomlReader& table) const override { discard_members(table, members_); }
  void write(TomlWriter& out, const Holder& holder) const override {
    write_members(out, members_, *alternative_of<T>(holder));
  }
  void document(DocBuilder& docs, const Holder& defaults) const override {
    const T* current = alternative_of<T>(defaults);
    document_members(docs, members_, current != nullptr ? *current : defaults_);
  }
  void names(std::vector<std::string_view>& out) const override {
    for (const auto& member : members_) member->names(out);
  }

 private:
  T defaults_;
  Members<T> members_;
};

/// The alternative T of Holder: `name` (and aliases) in configs, its keys and their defaults.
template <class Holder, class T>
AlternativePtr<Holder> alternative(std::string_view name, std::vector<std::string_view> aliases,
                                   std::string_view description, Members<T> members, T defaults = T{}) {
  return std::make_shared<VariantAlternative<Holder, T>>(name, std::move(aliases), description, std::move(defaults),
                                                         std::move(members));
}

/// An alternative that is a value of an enum member of a plain struct (an obstacle group's shape),
/// reading its keys into the same struct.
template <class Holder, class Enum>
class EnumAlternative final : public Alternative<Holder> {
 public:
  EnumAlternative(std::string_view name, std::string_view description, Enum Holder::*field, Enum value,
                  Members<Holder> members)
      : Alternative<Holder>(name, {}, description), field_(field), value_(value), members_(std::move(members)) {}

  bool holds(const Holder& holder) const override { return holder.*field_ == value_; }
  void read(TomlReader& table, Holder& holder) const override {
    holder.*field_ = value_;
    read_members(table, members_, holder);
  }
  void discard(TomlReader& table) const override { discard_members(table, members_); }
  void write(TomlWriter& out, const Holder& holder) const override { write_members(out, members_, holder); }
  void document(DocBuilder& docs, const Holder& defaults) const override {
    document_members(docs, members_, defaults);
  }
  void names(std::vector<std::string_view>& out) const override {
    for (const auto& member : members_) member->names(out);
  }

 private:
  Enum Holder::*field_;
  Enum value_;
  Members<Holder> members_;
};

template <class Holder, class Enum>
AlternativePtr<Holder> enum_alternative(std::string_view name, std::string_view description, Enum Holder::*field,
                                        Enum value, Members<Holder> members) {
  return std::make_shared<EnumAlternative<Holder, Enum>>(name, description, field, value, std::move(members));
}

/// A selector key and the alternatives it selects. `title` makes the choice an extension point
/// that `mcswarm list` shows (e.g. "Link models").
template <class Owner, class Holder>
class Choice final : public Member<Owner> {
 public:
  Choice(std::string_view selector, std::string_view title, std::string_view description, Access<Owner, Holder> access,
         std::vector<AlternativePtr<Holder>> alternatives)
      : selector_(selector),
        title_(title),
        description_(description),
        access_(std::move(access)),
        alternatives_(std::move(alternatives)) {}

  void read(TomlReader& table, Owner& owner) const override {
    Holder& holder = access_(owner);
    const Alternative<Holder>* chosen = current(holder);
    if (const auto name = table.string(selector_)) chosen = &find(table, *name);
    chosen->read(table, holder);
    for (const auto& other : alternatives_) {
      if (other.get() != chosen) other->discard(table);
    }
  }
  void discard(TomlReader& table) const override {
    table.consume(selector_);
    for (const auto& alternative : alternatives_) alternative->discard(table);
  }
  void write(TomlWriter& out, const Owner& owner) const override {
    const Holder& holder = access_(owner);
    const Alternative<Holder>* chosen = declared(holder);
    if (chosen == nullptr) {
      fail("{}: a custom alternative (set by code, e.g. a Python policy or link model) has no config text",
           selector_);
    }
    out.value(selector_, toml_literal(SweepValue{std::string(chosen->name())}));
    chosen->write(out, holder);
  }
  void document(DocBuilder& docs, const Owner& defaults) const override {
    const Holder& holder = access_(defaults);
    std::vector<std::string> names;
    for (const auto& alternative : alternatives_) names.push_back(fmt::format("\"{}\"", alternative->name()));
    {
      ConfigKeyInfo& row = docs.add(ConfigKeyInfo::Kind::kChoice, docs.path(selector_));
      row.type = fmt::format("{}", fmt::join(names, " | "));
      row.default_value = toml_literal(SweepValue{std::string(current(holder)->name())});
      row.description = std::string(description_);
      row.title = std::string(title_);
    }
    const std::string outer = docs.alternative;
    for (const auto& alternative : alternatives_) {
      docs.alternative = fmt::format("{} = \"{}\"", docs.path(selector_), alternative->name());
      ConfigKeyInfo& row = docs.add(ConfigKeyInfo::Kind::kAlternative, docs.path(selector_));
      row.description = std::string(alternative->description());
      row.value = std::string(alternative->name());
      row.aliases = {alternative->aliases().begin(), alternative->aliases().end()};
      alternative->document(docs, holder);
    }
    docs.alternative = outer;
  }
  void names(std::vector<std::string_view>& out) const override {
    out.push_back(selector_);
    for (const auto& alternative : alternatives_) alternative->names(out);
  }

 private:
  /// The declaration of the alternative `holder` holds; null for one that only code can set
  /// (CustomCohesion, CustomLinkModel).
  const Alternative<Holder>* declared(const Holder& holder) const {
    for (const auto& alternative : alternatives_) {
      if (alternative->holds(holder)) return alternative.get();
    }
    return nullptr;
  }
  const Alternative<Holder>* current(const Holder& holder) const {
    const Alternative<Holder>* alternative = declared(holder);
    MCSWARM_ASSERT(alternative != nullptr, "the defaults hold an alternative with no declaration in the key table");
    return alternative;
  }
  const Alternative<Holder>& find(const TomlReader& table, const std::string& name) const {
    std::vector<std::string_view> valid;
    for (const auto& alternative : alternatives_) {
      if (alternative->name() == name) return *alternative;
      for (const auto alias : alternative->aliases()) {
        if (alias == name) return *alternative;
      }
      valid.push_back(alternative->name());
    }
    std::vector<std::string_view> candidates = valid;
    for (const auto& alternative : alternatives_) {
      candidates.insert(candidates.end(), alternative->aliases().begin(), alternative->aliases().end());
    }
    table.fail_at(selector_, fmt::format("'{}' is not one of: {}{} (see `mcswarm list`)", name, fmt::join(valid, ", "),
                                         did_you_mean(name, candidates)));
  }

  std::string_view selector_;
  std::string_view title_;
  std::string_view description_;
  Access<Owner, Holder> access_;
  std::vector<AlternativePtr<Holder>> alternatives_;
};

template <class Owner, class Holder>
MemberPtr<Owner> choice(std::string_view selector, std::string_view title, std::string_view description,
                        Access<Owner, Holder> access, std::vector<AlternativePtr<Holder>> alternatives) {
  return std::make_shared<Choice<Owner, Holder>>(selector, title, description, std::move(access),
                                                 std::move(alternatives));
}

}  // namespace mcswarm::config_schema
