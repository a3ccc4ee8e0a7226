// Tests of tools/plot_results.py, run the way a user runs it: on a small database written by the
// ResultStore, with Debian's /usr/bin/python3 (python3-matplotlib). CI runs only ctest, so the
// script's test lives here. Without matplotlib the tests FAIL (never skip): the figures are a
// deliverable.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "mcswarm/experiment/result_store.hpp"
#include "store_test_support.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;

const std::string kPython = "/usr/bin/python3";
const std::string kScript = std::string(MCSWARM_SOURCE_DIR) + "/tools/plot_results.py";

// Runs a shell command; returns its exit status (-1 if it did not exit normally).
int run_command(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class PlotScript : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(run_command(kPython + " -c 'import matplotlib, numpy' 2>/dev/null"), 0)
        << kPython << " cannot import matplotlib and numpy: install Debian's python3-matplotlib and "
        << "python3-numpy (apt-get install python3-matplotlib python3-numpy, or scripts/ensure-deps.sh)";
  }

  // Runs the script with `arguments`; stdout and stderr go to files in the temporary directory.
  int plot(const std::string& arguments) {
    return run_command(kPython + " " + kScript + " " + arguments + " > " + (dir_ / "stdout.txt").string() + " 2> " +
                       (dir_ / "stderr.txt").string());
  }
  std::string stderr_text() const { return testing::read_file(dir_ / "stderr.txt"); }

  // 2 policies x 2 k x 3 seeds, 100 s each: k = 1/8 fills one panel of Figure 4 and leaves the
  // other (1/4) empty; k = 1 does the same for Figure 5; only the table's t = 95 s exists.
  std::filesystem::path small_database() {
    const std::vector<SweepAxis> axes{{"explorer.cohesion", {std::string("none"), std::string("mixed")}},
                                      {"radio.link.k", {0.125, 1.0}},
                                      SweepAxis::integers("arena.seed", 1, 3)};
    const auto path = dir_ / "small.sqlite";
    ResultStore store = ResultStore::open_study(path, testing::synthetic_study());
    for (const RunSpec& spec : testing::identified_sweep(axes)) testing::store_synthetic(store, spec, 100);
    store.set_meta("link.pdr_max", "0.95");  // and no link.d0: the script must say it uses 0.5
    return path;
  }

  // Two 61 x 61 map snapshots and the arena of reference seed 1.
  std::filesystem::path maps() {
    const auto maps_dir = dir_ / "maps";
    std::filesystem::create_directories(maps_dir);
    const char* statuses[] = {"Unknown", "Frontier", "Free", "Occupied"};
    for (const std::string label : {"constant", "none"}) {
      std::ofstream out(maps_dir / ("map_" + label + ".csv"));
      out << "cx,cy,status\n";
      for (int cy = 0; cy < 61; ++cy)
        for (int cx = 0; cx < 61; ++cx) out << cx << ',' << cy << ',' << statuses[(cx / 10 + cy / 20) % 4] << '\n';
    }
    const auto arenas =
        nlohmann::json::parse(testing::read_file(std::string(MCSWARM_TESTDATA_DIR) + "/reference-arenas.json"));
    std::ofstream(maps_dir / "arena.json") << arenas["arenas"][0].dump(1);
    return maps_dir;
  }

  testing::TempDir dir_;
};

TEST_F(PlotScript, WritesEveryFigureAndTableReproducibly) {
  const auto db = small_database();
  const auto out = dir_ / "figures";
  ASSERT_EQ(plot("--db " + db.string() + " --out " + out.string() + " --maps " + maps().string()), 0) << stderr_text();

  for (const std::string figure : {"fig4_coverage_k_1-8_1-4", "fig5_coverage_k_1-2_1", "fig_coverage_all_k", "fig3_pdr",
                                   "fig_hi_fraction", "fig1_maps"})
    for (const std::string extension : {".png", ".pdf"}) {
      const auto file = out / (figure + extension);
      ASSERT_TRUE(std::filesystem::exists(file)) << file;
      EXPECT_GT(std::filesystem::file_size(file), 1000U) << file;
    }
  EXPECT_THAT(stderr_text(), HasSubstr("no 'link.d0'; drawing Figure 3 with the paper's drop-off start (m) 0.5"));

  // The table: one row per policy and k at t = 95 s (the runs end at 100 s). None, k = 1/8 are
  // runs 0, 1, 2, whose coverage at 95 s is 95 / (100 + id + 1): the median is 95 / 102.
  const std::string table = testing::read_file(out / "coverage_table.csv");
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 1 + 2 * 2);
  EXPECT_THAT(table, HasSubstr("policy,k,time_s,runs,median,q25,q75\n"));
  EXPECT_THAT(table, HasSubstr(fmt::format("none,0.125,95,3,{},", 95.0 / 102.0)));
  const std::string markdown = testing::read_file(out / "coverage_table.md");
  EXPECT_THAT(markdown, HasSubstr("| Mixed criticality | 1 | 3 | "));
  EXPECT_THAT(markdown, HasSubstr("| No cohesion | 1/8 | 3 | 0.931 ["));

  // Law: the same database gives the same bytes (the PDFs carry no date).
  ASSERT_EQ(plot("--db " + db.string() + " --out " + (dir_ / "again").string()), 0) << stderr_text();
  for (const std::string file : {"fig4_coverage_k_1-8_1-4.pdf", "fig4_coverage_k_1-8_1-4.png", "fig3_pdr.pdf",
                                 "coverage_table.md", "coverage_table.csv"})
    EXPECT_EQ(testing::read_file(out / file), testing::read_file(dir_ / "again" / file)) << file;
}

TEST_F(PlotScript, FailsClearlyWithoutResults) {
  EXPECT_EQ(plot("--db " + (dir_ / "missing.sqlite").string() + " --out " + (dir_ / "out").string()), 1);
  EXPECT_THAT(stderr_text(), HasSubstr("missing.sqlite: no such result database"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "missing.sqlite"));

  { (void)ResultStore::open_study(dir_ / "empty.sqlite", testing::synthetic_study()); }
  EXPECT_EQ(plot("--db " + (dir_ / "empty.sqlite").string() + " --out " + (dir_ / "out").string()), 1);
  EXPECT_THAT(stderr_text(), HasSubstr("empty.sqlite has no finished runs"));
}

TEST_F(PlotScript, RejectsAMalformedMapWithFileAndLine) {
  const auto db = small_database();
  const auto maps_dir = dir_ / "bad_maps";
  std::filesystem::create_directories(maps_dir);
  std::ofstream(maps_dir / "map_x.csv") << "cx,cy,status\n0,0,Free\n3,4,Wall\n";
  EXPECT_EQ(plot("--db " + db.string() + " --out " + (dir_ / "out").string() + " --maps " + maps_dir.string()), 1);
  EXPECT_THAT(stderr_text(), HasSubstr("map_x.csv:3: unknown status 'Wall'"));
}

}  // namespace
}  // namespace mcswarm
