// Tests of what is made from the key table: docs/config.md (committed, and generated) and the text
// of `mcswarm list`.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "mcswarm/experiment/config_reference.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;
using Kind = ConfigKeyInfo::Kind;

TEST(ConfigDocs, TheCommittedReferenceIsTheGeneratedOne) {
  std::ifstream file(MCSWARM_SOURCE_DIR "/docs/config.md", std::ios::binary);
  std::ostringstream committed;
  committed << file.rdbuf();
  EXPECT_EQ(committed.str(), config_reference_markdown())
      << "docs/config.md is out of date: run `make docs` (mcswarm config docs --out docs/config.md)";
}

TEST(ConfigDocs, EveryKeyIsDeclaredOnceAndDescribed) {
  std::set<std::pair<std::string, std::string>> seen;
  std::size_t keys = 0;
  for (const ConfigKeyInfo& row : config_key_table()) {
    if (row.kind == Kind::kAlternative) continue;
    EXPECT_TRUE(seen.insert({row.path, row.alternative}).second) << row.path << " in " << row.alternative;
    EXPECT_FALSE(row.description.empty()) << row.path;
    EXPECT_FALSE(row.type.empty()) << row.path;
    if (row.kind == Kind::kKey) ++keys;
  }
  EXPECT_GT(keys, 50u);
}

std::size_t alternatives_of(const std::string& selector) {
  std::size_t count = 0;
  for (const ConfigKeyInfo& row : config_key_table()) count += row.kind == Kind::kAlternative && row.path == selector;
  return count;
}

TEST(ConfigDocs, EveryAlternativeOfTheSettingsIsDeclared) {
  // A new link model, MAC protocol or cohesion policy needs its declaration in config_keys.cpp.
  // CustomLinkModel and CustomCohesion are set by code (C++ or Python), never by a config.
  EXPECT_EQ(alternatives_of("radio.link.model"), std::variant_size_v<LinkModel::Alternative> - 1);
  EXPECT_EQ(alternatives_of("radio.mac.protocol"), std::variant_size_v<MacSettings>);
  EXPECT_EQ(alternatives_of("explorer.cohesion"), std::variant_size_v<CohesionPolicy> - 1);
  EXPECT_EQ(alternatives_of("arena.obstacle_groups[].shape"), 2u);
}

TEST(ConfigDocs, TheReferenceShowsTypesDefaultsRangesUnitsAndNotes) {
  const std::string docs = config_reference_markdown();
  EXPECT_THAT(docs, HasSubstr("| `k` | float | `0.25` | > 0 | 1/m | fall-off"));
  EXPECT_THAT(docs, HasSubstr("| `robot_count` | integer | `10` | in [1, 1024] |  | robots"));
  EXPECT_THAT(docs, HasSubstr("### `model = \"unit-disc\"`: PDR pdr up to range, 0 beyond"));
  EXPECT_THAT(docs, HasSubstr("### `cohesion = \"half\"` (or `hc`)"));
  EXPECT_THAT(docs, HasSubstr("| `half_coefficient` | float | `1.0` | >= 0 | points/m^3 |"));
  EXPECT_THAT(docs, HasSubstr("*Paper:* the paper's text has 400000/200000/100000"));
  EXPECT_THAT(docs, HasSubstr("## `[[radio.mac.buffers]]` with `radio.mac.protocol = \"mixed-criticality\"`"));
  EXPECT_THAT(docs, HasSubstr("| `expiry` | \"hi-only\" \\| \"always\" | `\"hi-only\"` |"));
  EXPECT_THAT(docs, HasSubstr("| `name` | string |  | required |"));
}

TEST(ConfigList, ShowsEveryAlternativeWithTheValuesARunWouldUse) {
  const std::string list = extension_list_text(builtin_config_source());
  EXPECT_THAT(list, HasSubstr("Link models (radio.link.model):\n* paper "));
  EXPECT_THAT(list, HasSubstr("      k = 0.25 1/m "));
  EXPECT_THAT(list, HasSubstr("  unit-disc "));
  EXPECT_THAT(list, HasSubstr("      range = 2.0 m "));
  EXPECT_THAT(list, HasSubstr("* mixed-criticality "));
  EXPECT_THAT(list, HasSubstr("  naive-broadcast "));
  EXPECT_THAT(list, HasSubstr("* mixed (mc) "));
  EXPECT_THAT(list, HasSubstr("      half_coefficient = 1.0 points/m^3 "));

  ConfigSource source = builtin_config_source();
  source.overrides.push_back(parse_assignment("radio.link.model=unit-disc"));
  source.overrides.push_back(parse_assignment("radio.link.range=3"));
  source.overrides.push_back(parse_assignment("radio.link.k=0.5"));
  const std::string changed = extension_list_text(source);
  EXPECT_THAT(changed, HasSubstr("* unit-disc "));
  EXPECT_THAT(changed, HasSubstr("      range = 3.0 m "));
  EXPECT_THAT(changed, HasSubstr("      k = 0.5 1/m "));  // what paper would use if selected
}

}  // namespace
}  // namespace mcswarm
