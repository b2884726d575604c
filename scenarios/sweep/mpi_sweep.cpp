// The MPI driver of a sweep: rank 0 owns the output folder (checks, sweep.json, results.jsonl,
// summaries) and shares the pending runs out round-robin in plan order (pending[k] to rank
// k mod N), the same partition on every rank; each rank runs its share as local `mite run`
// processes (-j per rank) and sends every finished run's line to rank 0, which appends it.
// The lines are the same bytes a local sweep writes, so the outputs equal a local run's.
#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <exception>

#include "scenarios/cli/exit_codes.hpp"
#include "scenarios/config/load.hpp"
#include "scenarios/cli/progress.hpp"
#include "scenarios/sweep/sweep_runner.hpp"

namespace mite::scenarios {
namespace {

using ojson = nlohmann::ordered_json;

constexpr int kTagLine = 1;  // a result line (JSON text)
constexpr int kTagDone = 2;  // a rank finished its share: {"interrupted", "simulation_failures", "failures"}

struct MpiSession {
  MpiSession() { MPI_Init(nullptr, nullptr); }
  ~MpiSession() { MPI_Finalize(); }
};

void send_text(const std::string& text, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, tag, MPI_COMM_WORLD);
}

// Receives the message `status` announced.
std::string receive_text(const MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  std::string text(static_cast<std::size_t>(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return text;
}

}  // namespace

int run_sweep_mpi(const SweepSpec& spec, const SweepOptions& options) {
  MpiSession session;
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);

  // Rank 0 opens the folder; every rank learns the pending runs (or that there is an error).
  std::unique_ptr<SweepFolder> folder;
  std::exception_ptr failure;
  std::vector<long long> header{0};  // [status, pending...]; status 0 ok, else the exit code
  if (rank == 0) {
    try {
      folder = std::make_unique<SweepFolder>(spec, options);
      for (std::size_t i : folder->pending()) header.push_back(static_cast<long long>(i));
    } catch (const InputError&) {
      failure = std::current_exception();
      header = {kExitBadInput};
    } catch (const std::exception&) {
      failure = std::current_exception();
      header = {kExitError};
    }
  }
  long long header_size = static_cast<long long>(header.size());
  MPI_Bcast(&header_size, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  header.resize(static_cast<std::size_t>(header_size));
  MPI_Bcast(header.data(), static_cast<int>(header_size), MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  if (header[0] != 0) {
    if (failure) std::rethrow_exception(failure);  // rank 0 reports it, once
    return static_cast<int>(header[0]);
  }
  const std::vector<PlannedRun> plan = plan_runs(spec);
  std::vector<std::size_t> mine;
  for (std::size_t k = 1; k < header.size(); ++k)
    if (static_cast<int>((k - 1) % static_cast<std::size_t>(ranks)) == rank) mine.push_back(static_cast<std::size_t>(header[k]));
  const std::string out_dir = options.out_dir.empty() ? "out/" + spec.name : options.out_dir;

  if (rank != 0) {
    const BatchOutcome outcome = run_batch(spec, plan, mine, out_dir, options.jobs, [](const ojson& line) { send_text(line.dump(), kTagLine); }, nullptr);
    const ojson done = {{"interrupted", outcome.interrupted}, {"simulation_failures", outcome.simulation_failures}, {"failures", outcome.failures}};
    send_text(done.dump(), kTagDone);
    return outcome.interrupted ? kExitInterrupted : outcome.failures.empty() ? kExitOk : kExitError;
  }

  folder->announce(std::to_string(ranks) + " MPI ranks x " + std::to_string(options.jobs) + (options.jobs == 1 ? " worker" : " workers"));
  const auto wall_start = std::chrono::steady_clock::now();
  ProgressLine progress(options.quiet, "runs", plan.size(), folder->finished());
  std::size_t failed = 0;
  auto record = [&](const ojson& line) {
    folder->record(line);
    if (line.value("exit_code", 0) != 0) ++failed;
    progress.update(folder->finished(), failed);
  };
  BatchOutcome total;
  int ranks_done = 0;
  auto take = [&](const MPI_Status& status) {
    const std::string text = receive_text(status);
    if (status.MPI_TAG == kTagLine) {
      record(ojson::parse(text));
      return;
    }
    const auto done = nlohmann::json::parse(text);
    total.interrupted = total.interrupted || done["interrupted"].get<bool>();
    total.simulation_failures += done["simulation_failures"].get<std::size_t>();
    for (const auto& f : done["failures"]) total.failures.push_back(f.get<std::string>());
    ++ranks_done;
  };
  auto drain = [&] {
    for (;;) {
      int waiting = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &waiting, &status);
      if (!waiting) return;
      take(status);
    }
  };
  const BatchOutcome own = run_batch(spec, plan, mine, out_dir, options.jobs, record, drain);
  while (ranks_done < ranks - 1) {
    MPI_Status status;
    MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
    take(status);
  }
  progress.finish();
  total.interrupted = total.interrupted || own.interrupted;
  total.simulation_failures += own.simulation_failures;
  total.failures.insert(total.failures.begin(), own.failures.begin(), own.failures.end());
  return folder->finish(total, std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
}

}  // namespace mite::scenarios
