// Bad result stores and bad targets through the program, each with its exit status (2: the store
// given is wrong; 1: what was asked could not be done) and a message naming the file and what is
// wrong with it: not a database, damaged (flipped bytes), another schema, another study, another
// behaviour version, read-only for a sweep, a missing store, --where keys and values, unwritable and
// full export targets, stores that cannot merge. Then what does work: read-only stores are read
// and exported, a store copied without its -wal file says so, mixing versions when asked.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <functional>
#include <random>

#include "cli_runner.hpp"
#include "mcswarm/core/version.hpp"
#include "mcswarm/experiment/result_store.hpp"
#include "process_support.hpp"

namespace mcswarm::test {
namespace {

using ::testing::HasSubstr;

// 2 policies x 3 seeds of 100 s: 6 runs, 600 series rows.
constexpr const char* kStudy = R"([experiment]
duration_s = 100
[[sweep.axes]]
key = "explorer.cohesion"
values = ["none", "mixed"]
[[sweep.axes]]
key = "experiment.seed"
range = [1, 3]
)";

void sql(const std::filesystem::path& db, const std::string& statements) {
  sqlite3* connection = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &connection), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(connection, statements.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
      << sqlite3_errmsg(connection);
  sqlite3_close(connection);
}

// Overwrites one page in the middle of the file with random bytes.
void flip_bytes(const std::filesystem::path& path) {
  constexpr std::size_t kPage = 4096;
  const std::size_t page = std::filesystem::file_size(path) / kPage / 2;
  std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
  file.seekp(static_cast<std::streamoff>(page * kPage));
  std::mt19937 random(7);
  for (std::size_t i = 0; i < kPage; ++i) file.put(static_cast<char>(random()));
}

// The same runs as `from`, as a program of behaviour version `version` would have stored them.
void relabel_behaviour(const std::filesystem::path& from, const std::filesystem::path& to, int version) {
  const ResultStore source = ResultStore::open_existing(from);
  ResultStore target = ResultStore::open_study(to, {source.study_config_text(), version, "a newer mcswarm"});
  for (StoredRun run : source.load_runs()) {
    const auto series = source.load_series(run.run_id);
    run.behaviour_version = version;
    run.run_id = run_id_for(run.config_text, version);
    target.copy_run(run, series);
  }
}

// `command_line` run as a user who may read but not write the files it did not make: as root, a
// user without privileges (root ignores permission bits); otherwise the user itself.
std::string without_write_access(const std::string& command_line) {
  if (geteuid() != 0) return command_line;
  return "setpriv --reuid=65534 --regid=65534 --clear-groups " + command_line;
}

// A folder holding a store nobody may write: as root, a plain folder and file (written by root,
// read by the unprivileged user); otherwise one whose permission bits forbid writing.
class ReadOnlyStore {
 public:
  ReadOnlyStore(const std::filesystem::path& original, const std::filesystem::path& folder)
      : folder_(folder), path_(folder / "store.sqlite") {
    std::filesystem::create_directories(folder);
    std::filesystem::copy_file(original, path_);
    chmod(path_.c_str(), 0444);
    chmod(folder.c_str(), 0555);
  }
  ReadOnlyStore(const ReadOnlyStore&) = delete;
  ReadOnlyStore& operator=(const ReadOnlyStore&) = delete;
  ~ReadOnlyStore() { chmod(folder_.c_str(), 0755); }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path folder_;
  std::filesystem::path path_;
};

// A folder the unprivileged user may write into.
std::filesystem::path open_folder(const std::filesystem::path& path) {
  std::filesystem::create_directories(path);
  chmod(path.c_str(), 0777);
  return path;
}

class StoreCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(fresh_dir("store-cli"));
    std::ofstream(*dir_ / "study.toml") << kStudy;
    const auto result = run_mcswarm({"sweep", "--config", (*dir_ / "study.toml").string(), "--db",
                                     (*dir_ / "good.sqlite").string(), "--jobs", "2"});
    ASSERT_EQ(result.exit_code, 0) << result.err;
  }
  static void TearDownTestSuite() { delete dir_; }

  static std::filesystem::path dir() { return *dir_; }
  static std::string config() { return (*dir_ / "study.toml").string(); }
  static std::filesystem::path good() { return *dir_ / "good.sqlite"; }

  // A copy of the good store under `name`.
  static std::filesystem::path copy_of_good(const std::string& name) {
    const auto path = *dir_ / name;
    std::filesystem::remove(path);
    std::filesystem::copy_file(good(), path);
    return path;
  }

 private:
  static std::filesystem::path* dir_;
};

std::filesystem::path* StoreCli::dir_ = nullptr;

struct BadInput {
  std::string name;
  std::function<std::string()> command;  ///< the command line (mcswarm and its arguments, quoted)
  int exit_code;
  std::vector<std::string> messages;  ///< each must appear in stderr
};

std::string mcswarm(std::initializer_list<std::string> arguments) {
  std::string line = shell_quote(MCSWARM_CLI_PATH);
  for (const std::string& argument : arguments) {
    line += ' ';
    line += shell_quote(argument);
  }
  return line;
}

TEST_F(StoreCli, BadStoresAndTargetsAreClearErrorsWithTheirExitStatus) {
  const auto text_file = dir() / "notes.sqlite";
  std::ofstream(text_file) << "this is a text file, not a database, long enough to have a header of 100 bytes......";
  const auto damaged = copy_of_good("damaged.sqlite");
  flip_bytes(damaged);
  const auto first_schema = dir() / "v1.sqlite";
  sql(first_schema, "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT); INSERT INTO meta VALUES ('schema_version', '1')");
  const auto later_schema = copy_of_good("v3.sqlite");
  sql(later_schema, "UPDATE meta SET value = '3' WHERE key = 'schema_version'");
  const auto foreign = dir() / "foreign.sqlite";
  sql(foreign, "CREATE TABLE measurements (x REAL)");
  const auto empty = dir() / "empty.sqlite";
  std::ofstream{empty};
  const auto newer = dir() / "newer.sqlite";
  relabel_behaviour(good(), newer, kBehaviourVersion + 1);
  const auto shorter = dir() / "shorter.sqlite";
  ASSERT_EQ(run_mcswarm({"sweep", "--config", config(), "--db", shorter.string(), "--duration", "5"}).exit_code, 0);
  const ReadOnlyStore read_only(good(), dir() / "read-only");
  const auto export_dir = (dir() / "csv").string();

  const std::vector<BadInput> cases{
      {"not a database (sweep)", [&] { return mcswarm({"sweep", "--config", config(), "--db", text_file}); }, 2,
       {text_file.string() + " is not an SQLite database"}},
      {"not a database (export)", [&] { return mcswarm({"export", "--db", text_file, "--csv", export_dir}); }, 2,
       {text_file.string() + " is not an SQLite database"}},
      {"flipped bytes (sweep)", [&] { return mcswarm({"sweep", "--config", config(), "--db", damaged}); }, 2,
       {damaged.string() + " is damaged", "copy it again together with its -wal file"}},
      {"flipped bytes (export)", [&] { return mcswarm({"export", "--db", damaged, "--csv", export_dir}); }, 2,
       {damaged.string() + " is damaged"}},
      {"flipped bytes (merge)", [&] { return mcswarm({"merge", (dir() / "m0.sqlite").string(), damaged}); }, 2,
       {damaged.string() + " is damaged"}},
      {"first schema version", [&] { return mcswarm({"sweep", "--config", config(), "--db", first_schema}); }, 2,
       {first_schema.string() + " is a result store of schema version 1", "run the sweep into a new --db"}},
      {"later schema version", [&] { return mcswarm({"export", "--db", later_schema, "--csv", export_dir}); }, 2,
       {later_schema.string() + " has result schema version 3, this program reads version 2"}},
      {"another program's database", [&] { return mcswarm({"sweep", "--config", config(), "--db", foreign}); }, 2,
       {foreign.string() + " is not an mcswarm result store (it has no meta table)"}},
      {"empty file", [&] { return mcswarm({"export", "--db", empty, "--csv", export_dir}); }, 2,
       {empty.string() + " is not an mcswarm result store (it has no tables)"}},
      {"missing store", [&] { return mcswarm({"export", "--db", (dir() / "absent.sqlite").string(), "--csv", export_dir}); },
       2, {"--db: File does not exist: ", "absent.sqlite"}},
      {"another config", [&] { return mcswarm({"sweep", "--config", config(), "--db", good(), "--duration", "7"}); }, 2,
       {good().string() + " belongs to a study with another base config", "duration_s"}},
      {"another behaviour version", [&] { return mcswarm({"sweep", "--config", config(), "--db", newer}); }, 2,
       {fmt::format("holds 6 runs of behaviour version {}; this program computes behaviour version {}",
                    kBehaviourVersion + 1, kBehaviourVersion),
        "--allow-mixed-versions"}},
      {"read-only store for a sweep",
       [&] { return without_write_access(mcswarm({"sweep", "--config", config(), "--db", read_only.path()})); }, 1,
       {read_only.path().string() + ": the store is read-only", "`mcswarm export` and `mcswarm plot` can read it"}},
      {"--where with an unknown key",
       [&] { return mcswarm({"export", "--db", good(), "--csv", export_dir, "--where", "policy=none,kk=1"}); }, 2,
       {"--where kk=1: 'kk' is neither a short name"}},
      {"--where with a value of another type",
       [&] { return mcswarm({"export", "--db", good(), "--csv", export_dir, "--where", "experiment.seed=one"}); }, 2,
       {"--where experiment.seed=one: experiment.seed is an integer in the stored runs, and one is a string"}},
      {"--where without a value", [&] { return mcswarm({"export", "--db", good(), "--csv", export_dir, "--where", "k"}); },
       2, {"--where: 'k' is not a condition"}},
      {"export into /proc", [&] { return mcswarm({"export", "--db", good(), "--csv", "/proc/x"}); }, 1,
       {"cannot create --csv folder '/proc/x'"}},
      {"merge of two studies",
       [&] { return mcswarm({"merge", (dir() / "m1.sqlite").string(), good(), shorter}); }, 2,
       {"belong to different studies", "duration_s"}},
      {"merge of two behaviour versions",
       [&] { return mcswarm({"merge", (dir() / "m2.sqlite").string(), good(), newer}); }, 2,
       {"merge: the inputs hold runs of different behaviour versions", "--allow-mixed-versions"}},
      {"merge into an input", [&] { return mcswarm({"merge", good(), good()}); }, 2,
       {"is both the output and an input"}},
      {"--shard out of range", [&] { return mcswarm({"sweep", "--db", good(), "--shard", "0/4"}); }, 2,
       {"--shard 0/4: expected I/N"}},
  };
  for (const BadInput& input : cases) {
    SCOPED_TRACE(input.name);
    const CliResult result = run_command(input.command());
    EXPECT_EQ(result.exit_code, input.exit_code) << result.err;
    for (const std::string& message : input.messages) EXPECT_THAT(result.err, HasSubstr(message));
    EXPECT_THAT(result.err, ::testing::Not(HasSubstr("unexpected error")));
  }
  // The refused sweeps left the good stores as they were.
  EXPECT_EQ(query_number(good(), "SELECT count(*) FROM runs"), 6);
  EXPECT_EQ(query_number(newer, "SELECT count(*) FROM runs"), 6);
  EXPECT_FALSE(std::filesystem::exists(dir() / "m2.sqlite") &&
               query_number(dir() / "m2.sqlite", "SELECT count(*) FROM runs") > 0);
}

TEST_F(StoreCli, AReadOnlyStoreIsReadAndExportedAsItIs) {
  const ReadOnlyStore read_only(good(), dir() / "ro-export");
  const auto out = open_folder(dir() / "ro-csv");
  const CliResult result =
      run_command(without_write_access(mcswarm({"export", "--db", read_only.path(), "--csv", out})));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("(6 runs)"));
  EXPECT_EQ(read_whole_file(out / "runs.csv") + read_whole_file(out / "series.csv"), exported(good(), dir() / "csv-good"));
  EXPECT_FALSE(std::filesystem::exists(read_only.path().string() + "-wal"));
  EXPECT_FALSE(std::filesystem::exists(read_only.path().string() + "-shm"));
}

TEST_F(StoreCli, AnExportOntoAFullDiskFailsAndLeavesNoFile) {
  const auto out = fresh_dir("store-cli-full");
  const auto db = dir() / "long.sqlite";  // 6 runs of 400 s: a series.csv of about 180 kB
  ASSERT_EQ(run_mcswarm({"sweep", "--config", config(), "--db", db.string(), "--duration", "400", "--jobs", "2"}).exit_code, 0);
  // A file size limit of 128 blocks of 512 bytes (64 kB: room for SQLite's 32 kB -shm file, not for
  // series.csv): writes beyond it fail with EFBIG, as on a full disk.
  const CliResult result =
      run_command("trap '' XFSZ; ulimit -f 128; exec " + mcswarm({"export", "--db", db, "--csv", out}));
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_THAT(result.err, HasSubstr("export file '" + (out / "series.csv").string() + "': cannot write: File too large"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(out), {}), 0) << "partial or temporary files were left";
}

TEST_F(StoreCli, AStoreCopiedWithoutItsLogSaysSo) {
  // A store as a sweep on another machine left it in its .sqlite file while it wrote: its owner row
  // checkpointed, its later runs only in the -wal file, which the copy left behind.
  const auto copy = copy_of_good("copied.sqlite");
  sql(copy, "INSERT INTO owners (owner, host, machine, pid, process_start, heartbeat) "
            "VALUES ('node7:42:1:0', 'node7', 'another-boot/pid:[1]', 42, '1', 0)");
  ASSERT_FALSE(std::filesystem::exists(copy.string() + "-wal"));
  const CliResult result = run_mcswarm({"export", "--db", copy.string(), "--csv", (dir() / "copied-csv").string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.err, HasSubstr("mcswarm: warning: " + copy.string() +
                                    " lists sweeps that were writing it but has no -wal file beside it"));
}

TEST_F(StoreCli, RunsOfAnotherBehaviourVersionAreAddedWhenAskedAndSelectedByWhere) {
  const auto mixed = dir() / "mixed.sqlite";
  relabel_behaviour(good(), mixed, kBehaviourVersion + 1);
  const auto result =
      run_mcswarm({"sweep", "--config", config(), "--db", mixed.string(), "--allow-mixed-versions", "--jobs", "2"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("6 runs in " + mixed.string() + ": 0 were already there, 6 run now"));
  EXPECT_EQ(query_number(mixed, "SELECT count(DISTINCT behaviour_version) FROM runs"), 2);
  const auto current = run_mcswarm({"export", "--db", mixed.string(), "--csv", (dir() / "mixed-csv").string(),
                                    "--where", fmt::format("behaviour_version={}", kBehaviourVersion)});
  ASSERT_EQ(current.exit_code, 0) << current.err;
  EXPECT_THAT(current.out, HasSubstr("(6 runs)"));
  EXPECT_EQ(read_whole_file(dir() / "mixed-csv" / "runs.csv") + read_whole_file(dir() / "mixed-csv" / "series.csv"),
            exported(good(), dir() / "mixed-reference"));
}

}  // namespace
}  // namespace mcswarm::test
