#include "mcswarm/mpi/mpi_study.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <mpi.h>

#include <chrono>
#include <cstring>
#include <exception>
#include <thread>
#include <unordered_map>

#include "mcswarm/core/error.hpp"
#include "mcswarm/core/version.hpp"
#include "mcswarm/experiment/progress.hpp"
#include "mcswarm/experiment/run.hpp"

namespace mcswarm {
namespace {

enum Tag : int { kRequest = 1, kWork, kRetry, kStop, kResult, kFailure, kDone };
constexpr int kRoot = 0;
constexpr std::size_t kRunIdLength = 16;  // run_id_for: 16 hex digits

// How often a waiting rank looks for a message: short enough to add nothing to a run's ~0.1 s,
// long enough to leave the core to the workers.
constexpr auto kRootPoll = std::chrono::milliseconds(1);
constexpr auto kWorkerPoll = std::chrono::microseconds(100);

class MpiSession {
 public:
  MpiSession() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (initialised != 0) fail_runtime("--mpi: MPI is already initialised");
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &threads_);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  ~MpiSession() { MPI_Finalize(); }

  [[nodiscard]] int rank() const { return rank_; }
  [[nodiscard]] int size() const { return size_; }
  [[nodiscard]] bool serialized_threads() const { return threads_ >= MPI_THREAD_SERIALIZED; }

 private:
  int threads_ = MPI_THREAD_SINGLE;
  int rank_ = 0;
  int size_ = 1;
};

// Completes a non-blocking operation by polling (see the header comment).
void wait_for(MPI_Request& request, std::chrono::microseconds poll) {
  for (;;) {
    int done = 0;
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done != 0) return;
    std::this_thread::sleep_for(poll);
  }
}

void send(const std::string& bytes, int destination, Tag tag) {
  MPI_Request request = MPI_REQUEST_NULL;
  MPI_Isend(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, destination, tag, MPI_COMM_WORLD, &request);
  wait_for(request, kWorkerPoll);
}

// --- Byte buffers for the messages. ---

class Writer {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof value);
  }
  void put_text(std::string_view text) {
    put(static_cast<std::uint64_t>(text.size()));
    bytes_.append(text);
  }
  [[nodiscard]] const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    if (bytes_.size() < sizeof value) fail_runtime("--mpi: a message from a worker is truncated");
    std::memcpy(&value, bytes_.data(), sizeof value);
    bytes_.remove_prefix(sizeof value);
    return value;
  }
  std::string get_text() {
    const auto size = get<std::uint64_t>();
    if (bytes_.size() < size) fail_runtime("--mpi: a message from a worker is truncated");
    std::string text(bytes_.substr(0, size));
    bytes_.remove_prefix(size);
    return text;
  }

 private:
  std::string_view bytes_;
};

std::string encode_work(const RunSpec& spec) {
  Writer out;
  out.put(static_cast<std::uint64_t>(spec.position));
  out.put_text(spec.run_id);
  return out.bytes();
}

std::string encode_record(const RunRecord& record) {
  Writer out;
  out.put(static_cast<std::uint64_t>(record.spec.position));
  out.put(record.wall_seconds);
  out.put_text(record.policy);
  out.put(record.k);
  out.put(record.seed);
  out.put(static_cast<std::uint64_t>(record.series.size()));
  for (const SecondSample& sample : record.series)
    for (const MetricColumn& column : kMetricColumns) std::visit([&](auto member) { out.put(sample.*member); }, column.member);
  return out.bytes();
}

RunRecord decode_record(std::string_view bytes, std::uint64_t& position) {
  Reader in(bytes);
  RunRecord record;
  position = in.get<std::uint64_t>();
  record.wall_seconds = in.get<double>();
  record.policy = in.get_text();
  record.k = in.get<double>();
  record.seed = in.get<std::uint64_t>();
  const auto samples = in.get<std::uint64_t>();
  record.series.resize(samples);
  for (SecondSample& sample : record.series)
    for (const MetricColumn& column : kMetricColumns)
      std::visit([&](auto member) { sample.*member = in.get<std::remove_reference_t<decltype(sample.*member)>>(); },
                 column.member);
  return record;
}

std::string encode_failure(std::string_view message) {
  Writer out;
  out.put_text(message);
  return out.bytes();
}

// Receives the message that `status` (from a probe) announced.
std::string receive(const MPI_Status& status) {
  int size = 0;
  MPI_Get_count(&status, MPI_BYTE, &size);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  MPI_Recv(bytes.data(), size, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return bytes;
}

// What every rank must agree on before any run is handed out: the study's base config and the
// size of its expansion.
struct Fingerprint {
  std::uint64_t config_hash = 0;
  std::uint64_t expansion_size = 0;
};

// --- Rank 0 ---

StudyOutcome serve(const StudyOptions& options, const StudyPlan& plan, StudySession& session, int workers) {
  std::unordered_map<std::uint64_t, const RunSpec*> by_position;
  for (const RunSpec& spec : plan.runs) by_position.emplace(spec.position, &spec);

  std::optional<ProgressReporter> progress;
  if (options.progress != nullptr) {
    ProgressOptions progress_options;
    progress_options.terminal = options.terminal;
    progress.emplace(session.total(), session.already_done(), *options.progress, progress_options);
  }
  std::optional<std::string> failure;
  std::size_t failures = 0;
  const auto record_failure = [&](std::string message) {
    ++failures;
    if (!failure) failure = std::move(message);
  };
  bool exhausted = false;
  const auto start = std::chrono::steady_clock::now();
  const auto cancelled = [&] { return options.cancel != nullptr && options.cancel->load(); };

  int active = workers;
  while (active > 0) {
    int pending = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &pending, &status);
    if (pending == 0) {
      std::this_thread::sleep_for(kRootPoll);
      continue;
    }
    const std::string bytes = receive(status);
    const int worker = status.MPI_SOURCE;
    switch (status.MPI_TAG) {
      case kRequest: {
        if (failure || cancelled() || exhausted) {
          send({}, worker, kStop);
          break;
        }
        SourceAnswer answer;
        try {
          answer = session.next();
        } catch (const std::exception& error) {
          record_failure(fmt::format("handing out runs failed: {}", error.what()));
          send({}, worker, kStop);
          break;
        }
        if (answer.spec) {
          send(encode_work(*answer.spec), worker, kWork);
        } else if (answer.exhausted) {
          exhausted = true;
          send({}, worker, kStop);
        } else {
          send({}, worker, kRetry);
        }
        break;
      }
      case kResult: {
        std::uint64_t position = 0;
        try {
          RunRecord record = decode_record(bytes, position);
          const auto spec = by_position.find(position);
          if (spec == by_position.end())
            fail_runtime("rank {} sent the result of run #{}, which this study does not have", worker, position);
          record.spec = *spec->second;
          session.store(record);
          if (progress) progress->run_finished();
        } catch (const std::exception& error) {
          record_failure(fmt::format("run #{} from rank {} could not be stored: {}", position, worker, error.what()));
        }
        break;
      }
      case kFailure: {
        try {
          Reader in(bytes);
          record_failure(fmt::format("rank {}: {}", worker, in.get_text()));
        } catch (const std::exception& error) {
          record_failure(fmt::format("rank {} failed: {}", worker, error.what()));
        }
        break;
      }
      case kDone:
        --active;
        break;
      default:
        record_failure(fmt::format("rank {} sent a message with the unknown tag {}", worker, status.MPI_TAG));
    }
  }
  if (progress) progress->finish();
  const double wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  StudyOutcome outcome = session.finish(!exhausted && !failure && cancelled(), wall_seconds);
  if (failure) {
    if (failures > 1) fail_runtime("{} (and {} more failures)", *failure, failures - 1);
    fail_runtime("{}", *failure);
  }
  return outcome;
}

// --- Workers ---

void work(const ConfigSource& source, const StudyOptions& options, const std::vector<RunSpec>& expansion) {
  const auto request = [&]() -> SourceAnswer {
    send({}, kRoot, kRequest);
    // The answer: at most a position and a run id.
    std::string buffer(sizeof(std::uint64_t) * 2 + kRunIdLength + 64, '\0');
    MPI_Request pending = MPI_REQUEST_NULL;
    MPI_Status status;
    MPI_Irecv(buffer.data(), static_cast<int>(buffer.size()), MPI_BYTE, kRoot, MPI_ANY_TAG, MPI_COMM_WORLD, &pending);
    for (;;) {
      int done = 0;
      MPI_Test(&pending, &done, &status);
      if (done != 0) break;
      std::this_thread::sleep_for(kWorkerPoll);
    }
    if (status.MPI_TAG == kStop) return {.spec = std::nullopt, .exhausted = true};
    if (status.MPI_TAG == kRetry) return {.spec = std::nullopt, .exhausted = false};
    Reader in(buffer);
    const auto position = in.get<std::uint64_t>();
    const std::string run_id = in.get_text();
    if (position >= expansion.size())
      fail_runtime("rank 0 handed out run #{}, but this rank's study has only {} runs", position, expansion.size());
    RunSpec spec = expansion[position];
    spec.run_id = run_id_for(effective_config_text(source, spec.assignments), kBehaviourVersion);
    if (spec.run_id != run_id)
      fail_runtime("run #{} ({}) is {} on rank 0 but {} here: the ranks read different configs (is the same config "
                   "file on every node?)",
                   position, spec.key(), run_id, spec.run_id);
    return {.spec = std::move(spec), .exhausted = false};
  };
  const auto deliver = [](const RunRecord& record) { send(encode_record(record), kRoot, kResult); };
  try {
    (void)run_batch(request, {.jobs = options.jobs, .cancel = options.cancel}, make_run_function(source), deliver);
  } catch (const std::exception& error) {
    send(encode_failure(error.what()), kRoot, kFailure);
  }
  send({}, kRoot, kDone);
}

}  // namespace

std::optional<StudyOutcome> run_study_mpi(const ConfigSource& source, const StudyOptions& options) {
  MpiSession mpi;
  const bool root = mpi.rank() == kRoot;
  if (mpi.size() == 1) return run_study(source, options);  // nothing to distribute

  // Start-up, in lock step: every rank expands the study; rank 0's fingerprint goes to all, each
  // worker compares; rank 0 plans and opens the store; then everyone learns who failed.
  std::exception_ptr failure;
  std::vector<RunSpec> expansion;
  Fingerprint own;
  try {
    if (!mpi.serialized_threads() && resolve_jobs(options.jobs) > 1)
      fail("--mpi: this MPI library cannot be called from several threads (MPI_THREAD_SERIALIZED); use --jobs 1");
    expansion = expand_study(source, options);
    own = {fnv1a64(effective_config_text(source, {})), expansion.size()};
  } catch (...) {
    failure = std::current_exception();
  }
  Fingerprint reference = own;
  MPI_Bcast(&reference, sizeof reference, MPI_BYTE, kRoot, MPI_COMM_WORLD);
  if (!failure && !root && (reference.config_hash != own.config_hash || reference.expansion_size != own.expansion_size))
    failure = std::make_exception_ptr(Error(
        fmt::format("--mpi: rank {} read another study than rank 0 ({} runs, config hash {:016x}; rank 0: {} runs, "
                    "{:016x}); give every rank the same config file and options",
                    mpi.rank(), own.expansion_size, own.config_hash, reference.expansion_size, reference.config_hash),
        ErrorKind::kUsage));

  std::optional<StudyPlan> plan;
  std::optional<StudySession> session;
  if (root && !failure) {
    try {
      plan = plan_study(source, options);
      session.emplace(source, *plan, options);
    } catch (...) {
      failure = std::current_exception();
    }
  }
  const int failed_here = failure ? 1 : 0;
  std::vector<int> failed(static_cast<std::size_t>(mpi.size()), 0);
  MPI_Allgather(&failed_here, 1, MPI_INT, failed.data(), 1, MPI_INT, MPI_COMM_WORLD);
  if (failed[kRoot] != 0) {
    if (root) std::rethrow_exception(failure);
    return std::nullopt;  // rank 0 says what went wrong, once
  }
  std::vector<int> failed_workers;
  for (int rank = 1; rank < mpi.size(); ++rank)
    if (failed[static_cast<std::size_t>(rank)] != 0) failed_workers.push_back(rank);
  if (!failed_workers.empty()) {
    if (failure) std::rethrow_exception(failure);
    if (root) fail_runtime("--mpi: rank(s) {} could not start (see their messages)", fmt::join(failed_workers, ", "));
    return std::nullopt;
  }

  if (root) return serve(options, *plan, *session, mpi.size() - 1);
  work(source, options, expansion);
  return std::nullopt;
}

extern "C" void mcswarm_run_study_mpi(const ConfigSource* source, const StudyOptions* options,
                                      std::optional<StudyOutcome>* outcome) {
  *outcome = run_study_mpi(*source, *options);
}

}  // namespace mcswarm
