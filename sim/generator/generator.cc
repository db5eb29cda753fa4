#include "sim/generator/generator.h"

#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "core/common/check.h"
#include "core/common/interrupt_cleanup.h"
#include "core/common/progress.h"
#include "datasets/schema.h"
#include "sim/control/ik_network_cache.h"
#include "sim/world/objects.h"

namespace nicobench::sim {
namespace {

// The fixed-size head of one message from a worker; `length` frames and phases follow.
// A negative trial index announces an error: `length` bytes of text follow instead.
struct MessageHead {
  std::int64_t trial = 0;
  std::int64_t length = 0;
  std::int32_t action = 0;
  std::int32_t object = 0;
  std::int32_t grasp = 0;
  std::int32_t attempt = 0;
  std::uint64_t trial_seed = 0;
  std::uint64_t ode_seed = 0;
  std::int64_t failures[kFailureCauseCount] = {};
  FailurePhaseCounts failure_phases{};
  std::int64_t pose_resamples = 0;
};

void WriteAll(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) _exit(3);  // the parent is gone: nothing left to do
    p += n;
    size -= static_cast<std::size_t>(n);
  }
}

// False on end of file before any byte; throws on a partial message.
bool ReadAll(int fd, void* data, std::size_t size) {
  char* p = static_cast<char*>(data);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::read(fd, p + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw InternalError(std::string("generator: read from worker: ") + std::strerror(errno));
    if (n == 0) {
      if (done == 0) return false;
      throw InternalError("generator: a worker died in the middle of a message");
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// The worker's life: grab trials from the shared counter until none are left.
[[noreturn]] void WorkerMain(const RobotModel& model, const GenerateOptions& options,
                             std::atomic<std::int64_t>* next, std::int64_t end, int fd) {
  int status = 0;
  try {
    TrialRunner runner(model, options.runner);
    for (;;) {
      const std::int64_t trial = next->fetch_add(1);
      if (trial >= end) break;
      TrialResult result = runner.Run(options.seed, trial);
      MessageHead head;
      head.trial = trial;
      head.length = result.length();
      head.action = static_cast<std::int32_t>(result.plan.action);
      head.object = result.plan.object;
      head.grasp = static_cast<std::int32_t>(result.plan.grasp);
      head.attempt = result.plan.attempt;
      head.trial_seed = result.plan.trial_seed;
      head.ode_seed = result.plan.ode_seed;
      for (int c = 0; c < kFailureCauseCount; ++c) head.failures[c] = result.failures[c];
      head.failure_phases = result.failure_phases;
      head.pose_resamples = result.pose_resamples;
      WriteAll(fd, &head, sizeof(head));
      WriteAll(fd, result.frames.data(), result.frames.size() * sizeof(float));
      WriteAll(fd, result.phases.data(), result.phases.size() * sizeof(std::int32_t));
    }
  } catch (const std::exception& e) {
    const std::string text = e.what();
    MessageHead head;
    head.trial = -1;
    head.length = static_cast<std::int64_t>(text.size());
    WriteAll(fd, &head, sizeof(head));
    WriteAll(fd, text.data(), text.size());
    status = 1;
  }
  ::close(fd);
  // No exit handlers or destructors of the parent's objects in the child.
  _exit(status);
}

// {"timeout": {"closing": 3, ..}, ..}: only the phases with failed attempts; "planning" for
// attempts refused before their first frame.
nlohmann::ordered_json RetryPhasesJson(const FailurePhaseCounts& counts) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (int c = 1; c < kFailureCauseCount; ++c) {
    nlohmann::ordered_json by_phase = nlohmann::ordered_json::object();
    for (int p = 0; p <= kPhaseCount; ++p) {
      const std::int64_t n = counts[static_cast<std::size_t>(c)][static_cast<std::size_t>(p)];
      if (n == 0) continue;
      by_phase[p == kPlanningFailure ? std::string("planning")
                                     : std::string(PhaseName(static_cast<Phase>(p)))] = n;
    }
    j[std::string(FailureCauseName(static_cast<FailureCause>(c)))] = by_phase;
  }
  return j;
}

}  // namespace

std::int64_t GenerationStats::total_retries() const {
  std::int64_t total = 0;
  for (std::int64_t r : retries) total += r;
  return total;
}

std::string GenerationStats::ToJson() const {
  nlohmann::ordered_json j;
  j["trials"] = trials;
  j["frames"] = frames;
  j["mean_frames_per_trial"] = trials > 0 ? static_cast<double>(frames) / trials : 0.0;
  nlohmann::ordered_json r = nlohmann::ordered_json::object();
  for (int c = 1; c < kFailureCauseCount; ++c) {
    r[std::string(FailureCauseName(static_cast<FailureCause>(c)))] = retries[c];
  }
  j["retries"] = r;
  j["retry_phases"] = RetryPhasesJson(retry_phases);
  j["retries_total"] = total_retries();
  j["pose_resamples"] = pose_resamples;
  j["trials_retried"] = trials_retried;
  j["workers"] = workers;
  j["wall_seconds"] = wall_seconds;
  j["frames_per_second"] = frames_per_second();
  j["trials_per_second"] = trials_per_second();
  j["real_time_factor"] = real_time_factor();
  return j.dump();
}

std::string GenerationStats::FileJson() const {
  nlohmann::ordered_json j;
  j["trials"] = trials;
  j["frames"] = frames;
  nlohmann::ordered_json r = nlohmann::ordered_json::object();
  for (int c = 1; c < kFailureCauseCount; ++c) {
    r[std::string(FailureCauseName(static_cast<FailureCause>(c)))] = retries[c];
  }
  j["retries"] = r;
  j["retry_phases"] = RetryPhasesJson(retry_phases);
  j["retries_total"] = total_retries();
  j["pose_resamples"] = pose_resamples;
  j["trials_retried"] = trials_retried;
  j["wall_seconds"] = wall_seconds;
  return j.dump();
}

std::pair<std::int64_t, std::int64_t> ShardRange(std::int64_t trials, const ShardSpec& shard) {
  NB_THROW_UNLESS(
      shard.count >= 1 && shard.index >= 0 && shard.index < shard.count,
      "shard: expected I/K with 0 <= I < K, got " << shard.index << "/" << shard.count);
  NB_THROW_UNLESS(trials >= shard.count, "shard: expected at least one trial per shard, got "
                                             << trials << " trials for " << shard.count
                                             << " shards");
  return {trials * shard.index / shard.count, trials * (shard.index + 1) / shard.count};
}

GenerationStats GenerateTrials(const RobotModel& model, const GenerateOptions& options,
                               std::int64_t begin, std::int64_t end,
                               const std::function<void(TrialResult&&)>& sink) {
  NB_THROW_UNLESS(options.workers >= 1, "workers: expected >= 1, got " << options.workers);
  NB_DEMAND(begin <= end);
  const auto start_time = std::chrono::steady_clock::now();
  GenerationStats stats;
  const std::int64_t count = end - begin;
  const int workers =
      static_cast<int>(std::min<std::int64_t>(options.workers, std::max<std::int64_t>(count, 1)));
  stats.workers = workers;

  // The shared trial counter.
  void* shared = ::mmap(nullptr, sizeof(std::atomic<std::int64_t>), PROT_READ | PROT_WRITE,
                        MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  NB_DEMAND(shared != MAP_FAILED);
  auto* next = new (shared) std::atomic<std::int64_t>(begin);

  std::vector<pid_t> pids;
  std::vector<int> fds;
  for (int w = 0; w < workers; ++w) {
    int pipe_fds[2];
    NB_DEMAND(::pipe(pipe_fds) == 0);
    const pid_t pid = ::fork();
    NB_DEMAND(pid >= 0);
    if (pid == 0) {
      ResetInterruptHandlersInChild();
      ::close(pipe_fds[0]);
      for (int fd : fds) ::close(fd);
      WorkerMain(model, options, next, end, pipe_fds[1]);
    }
    ::close(pipe_fds[1]);
    RegisterWorkerProcess(pid);
    pids.push_back(pid);
    fds.push_back(pipe_fds[0]);
  }

  Progress progress("generate", count, "trials", options.progress && StderrIsTerminal());
  std::map<std::int64_t, TrialResult> pending;
  std::int64_t next_out = begin;
  std::string error;
  std::vector<bool> open(fds.size(), true);
  int open_count = workers;
  try {
    while (open_count > 0) {
      std::vector<pollfd> polls;
      std::vector<int> which;
      for (std::size_t w = 0; w < fds.size(); ++w) {
        if (!open[w]) continue;
        polls.push_back(pollfd{fds[w], POLLIN, 0});
        which.push_back(static_cast<int>(w));
      }
      const int ready = ::poll(polls.data(), polls.size(), -1);
      if (ready < 0 && errno == EINTR) continue;
      NB_DEMAND(ready > 0);
      for (std::size_t i = 0; i < polls.size(); ++i) {
        if ((polls[i].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
        const int w = which[i];
        MessageHead head;
        if (!ReadAll(fds[w], &head, sizeof(head))) {
          open[w] = false;
          --open_count;
          continue;
        }
        if (head.trial < 0) {
          std::string text(static_cast<std::size_t>(head.length), '\0');
          ReadAll(fds[w], text.data(), text.size());
          if (error.empty()) error = text;
          continue;
        }
        TrialResult result;
        result.frames.resize(static_cast<std::size_t>(head.length) * kColumnCount);
        result.phases.resize(static_cast<std::size_t>(head.length));
        NB_DEMAND(ReadAll(fds[w], result.frames.data(), result.frames.size() * sizeof(float)));
        NB_DEMAND(
            ReadAll(fds[w], result.phases.data(), result.phases.size() * sizeof(std::int32_t)));
        result.plan.trial = head.trial;
        result.plan.action = static_cast<ActionKind>(head.action);
        result.plan.object = head.object;
        result.plan.grasp = static_cast<GraspKind>(head.grasp);
        result.plan.attempt = head.attempt;
        result.plan.trial_seed = head.trial_seed;
        result.plan.ode_seed = head.ode_seed;
        for (int c = 0; c < kFailureCauseCount; ++c) result.failures[c] = head.failures[c];
        result.failure_phases = head.failure_phases;
        result.pose_resamples = head.pose_resamples;
        pending.emplace(head.trial, std::move(result));
      }
      // Hand out every trial that is next in order.
      while (error.empty()) {
        auto it = pending.find(next_out);
        if (it == pending.end()) break;
        TrialResult result = std::move(it->second);
        pending.erase(it);
        stats.frames += result.length();
        ++stats.trials;
        for (int c = 0; c < kFailureCauseCount; ++c) stats.retries[c] += result.failures[c];
        for (std::size_t c = 0; c < stats.retry_phases.size(); ++c) {
          for (std::size_t p = 0; p < stats.retry_phases[c].size(); ++p) {
            stats.retry_phases[c][p] += result.failure_phases[c][p];
          }
        }
        stats.pose_resamples += result.pose_resamples;
        if (result.plan.attempt > 0) ++stats.trials_retried;
        sink(std::move(result));
        progress.Advance();
        ++next_out;
      }
      if (!error.empty()) break;
    }
  } catch (...) {
    for (pid_t pid : pids) ::kill(pid, SIGTERM);
    for (int fd : fds) ::close(fd);
    for (pid_t pid : pids) ::waitpid(pid, nullptr, 0);
    for (pid_t pid : pids) UnregisterWorkerProcess(pid);
    ::munmap(shared, sizeof(std::atomic<std::int64_t>));
    throw;
  }
  if (!error.empty()) {
    for (pid_t pid : pids) ::kill(pid, SIGTERM);
  }
  for (int fd : fds) ::close(fd);
  bool worker_failed = false;
  for (pid_t pid : pids) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) worker_failed = true;
    UnregisterWorkerProcess(pid);
  }
  ::munmap(shared, sizeof(std::atomic<std::int64_t>));
  if (!error.empty()) throw InternalError("generate: " + error);
  if (worker_failed || next_out != end) {
    throw InternalError("generate: a worker process died before finishing its trials");
  }
  progress.Finish();
  stats.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return stats;
}

std::string AttachIkNetwork(const RobotModel& model, TrialRunnerOptions* runner,
                            const std::filesystem::path& cache_path,
                            const Parallelism& parallelism) {
  if (IkMethodOf(runner->simulator) != IkMethod::kNetwork) return "";
  if (cache_path.has_parent_path()) std::filesystem::create_directories(cache_path.parent_path());
  const LoadedIkNetwork ik =
      LoadOrTrainIkNetwork(model, IkTrainingOptions{}, cache_path, parallelism);
  runner->ik_network = std::make_shared<const IkNetwork>(ik.model.network);
  std::ostringstream line;
  if (ik.trained) {
    line << "trained the IK network in " << ik.model.report.training_seconds << " s, wrote ";
  } else {
    line << "IK network from ";
  }
  line << cache_path.string() << " (" << IkNetworkHash(ik.model.network) << ")";
  return line.str();
}

GenerationStats GenerateDataset(const RobotModel& model, const GenerateOptions& options,
                                const std::filesystem::path& out) {
  NB_THROW_UNLESS(options.trials >= 1, "trials: expected >= 1, got " << options.trials);
  NB_THROW_UNLESS(options.workers >= 1, "workers: expected >= 1, got " << options.workers);
  const auto [begin, end] = ShardRange(options.trials, options.shard);

  DatasetMetadata metadata;
  metadata.seed = options.seed;
  for (const ObjectSpec& object : AllObjects()) metadata.object_names.push_back(object.name);
  metadata.trials_requested = options.trials;
  metadata.shard = options.shard;
  metadata.simulator_options = SimulatorOptionsToJson(options.runner.simulator).dump();
  metadata.ik = IkMethodName(IkMethodOf(options.runner.simulator));
  // Attached once here, before the workers fork, so they never train it concurrently.
  GenerateOptions attached = options;
  if (IkMethodOf(options.runner.simulator) == IkMethod::kNetwork) {
    if (attached.runner.ik_network == nullptr) {
      const std::string line = AttachIkNetwork(model, &attached.runner,
                                               attached.runner.ik_network_cache,
                                               Parallelism(options.workers));
      if (options.progress) std::cerr << "generate: " << line << "\n";
    }
    metadata.ik_network_hash = IkNetworkHash(*attached.runner.ik_network);
  }
  DatasetWriter writer(out, metadata);
  GenerationStats stats =
      GenerateTrials(model, attached, begin, end, [&writer](TrialResult&& result) {
        TrialRecord record;
        record.index = result.plan.trial;
        record.action = static_cast<std::int32_t>(result.plan.action);
        record.object = result.plan.object;
        record.grasp = static_cast<std::int32_t>(result.plan.grasp);
        record.seed = result.plan.trial_seed;
        record.retries = result.plan.attempt;
        writer.AppendTrial(record, std::span<const float>(result.frames),
                           std::span<const std::int32_t>(result.phases));
      });
  writer.Finish(stats.FileJson());
  return stats;
}

}  // namespace nicobench::sim
