#include "softvdb/farm/SlurmQueue.h"

#include "softvdb/core/Error.h"
#include "softvdb/farm/Process.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <sstream>
#include <thread>

namespace softvdb {

namespace {

// squeue's fields, '|'-separated, the comment last (it may hold anything).
constexpr const char* kTaskFormat = "%F|%K|%T|%r|%k";

std::string oneLine(std::string text)
{
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) text.pop_back();
    std::replace(text.begin(), text.end(), '\n', ' ');
    return text;
}

bool parseIndex(const std::string& text, int& index)
{
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || text.size() > 9) return false;
    index = std::stoi(text);
    return true;
}

std::vector<SlurmTask> parseTasks(const std::string& out)
{
    std::vector<SlurmTask> tasks;
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        std::vector<std::string> f;
        std::size_t at = 0;
        for (int i = 0; i < 4; ++i) {
            const std::size_t bar = line.find('|', at);
            if (bar == std::string::npos) break;
            f.push_back(line.substr(at, bar - at));
            at = bar + 1;
        }
        if (f.size() != 4) continue;
        SlurmTask task;
        task.arrayJob = f[0];
        if (!parseIndex(f[1], task.index)) task.index = -1;
        task.state = f[2];
        task.reason = f[3];
        task.comment = line.substr(at);
        tasks.push_back(std::move(task));
    }
    return tasks;
}

bool unknownJob(const ProcessResult& r) { return r.err.find("Invalid job id") != std::string::npos; }

/// Terminal states sacct reports, by array index; nothing when sacct does
/// not answer (no accounting).
std::optional<std::map<int, std::string>> sacctStates(const std::string& jobId, bool& anyActive)
{
    anyActive = false;
    ProcessResult r;
    try {
        r = runProcess({"sacct", "-n", "-P", "-X", "-j", jobId, "-o", "JobID,State"});
    } catch (const IoError&) {
        return std::nullopt;
    }
    if (r.exitCode != 0) return std::nullopt;
    std::map<int, std::string> states;
    std::istringstream in(r.out);
    for (std::string line; std::getline(in, line);) {
        const std::size_t bar = line.find('|');
        if (bar == std::string::npos) continue;
        const std::string id = line.substr(0, bar);
        std::string state = line.substr(bar + 1);
        state = state.substr(0, state.find(' ')); // "CANCELLED by 0"
        const std::size_t underscore = id.find('_');
        int index = -1;
        if (underscore == std::string::npos || !parseIndex(id.substr(underscore + 1), index)) {
            anyActive = anyActive || state == "PENDING" || state == "RUNNING";
            continue;
        }
        if (state == "PENDING" || state == "RUNNING" || state == "REQUEUED" || state == "SUSPENDED") anyActive = true;
        states[index] = state;
    }
    return states;
}

/// squeue with retries: its output, or IoError after the patience.
std::string askSqueue(const std::vector<std::string>& argv, const SlurmPatience& patience, bool& gone,
                      const std::string& jobId)
{
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    double wait = patience.firstWait;
    gone = false;
    for (;;) {
        std::string failure;
        try {
            const ProcessResult r = runProcess(argv);
            if (r.exitCode == 0) return r.out;
            if (!jobId.empty() && unknownJob(r)) {
                gone = true; // ended and forgotten: the controller says so
                return {};
            }
            failure =
                "squeue failed (exit " + std::to_string(r.exitCode) + "): " + oneLine(r.err.empty() ? r.out : r.err);
        } catch (const IoError& e) {
            failure = e.what();
        }
        // A second opinion before waiting: sacct reads the accounting
        // database, which answers while the controller does not.
        if (!jobId.empty()) {
            bool anyActive = false;
            if (const auto states = sacctStates(jobId, anyActive); states && !states->empty() && !anyActive) {
                gone = true;
                return {};
            }
        }
        const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
        if (elapsed >= patience.seconds) {
            throw IoError("Slurm did not answer for " + std::to_string(int(elapsed)) + " s (" + failure + ")"
                          + (jobId.empty() ? std::string()
                                           : "; the tasks of job " + jobId
                                     + " may still be running: check with "
                                       "'squeue -j "
                                     + jobId + "' before running the same command again"));
        }
        if (patience.retrying) patience.retrying(failure + "; asking again in " + std::to_string(int(wait)) + " s");
        std::this_thread::sleep_for(std::chrono::duration<double>(wait));
        wait = std::min(15.0, 2.0 * wait);
    }
}

} // namespace

std::vector<SlurmTask> activeTasks(const std::string& jobId, const SlurmPatience& patience)
{
    bool gone = false;
    const std::string out = askSqueue({"squeue", "-h", "-r", "-j", jobId, "-o", kTaskFormat}, patience, gone, jobId);
    return gone ? std::vector<SlurmTask>{} : parseTasks(out);
}

std::vector<SlurmTask> userActiveTasks(const SlurmPatience& patience)
{
    bool gone = false;
    return parseTasks(
        askSqueue({"squeue", "-h", "-r", "-u", std::to_string(::geteuid()), "-o", kTaskFormat}, patience, gone, ""));
}

std::map<int, std::string> endedTaskStates(const std::string& jobId)
{
    std::map<int, std::string> states;
    try {
        const ProcessResult r = runProcess({"scontrol", "-o", "show", "job", jobId});
        if (r.exitCode == 0) {
            std::istringstream in(r.out);
            for (std::string line; std::getline(in, line);) {
                const auto field = [&](const std::string& name) {
                    const std::size_t at = line.find(" " + name + "=");
                    if (at == std::string::npos) return std::string();
                    const std::size_t from = at + name.size() + 2;
                    return line.substr(from, line.find(' ', from) - from);
                };
                int index = -1;
                if (parseIndex(field("ArrayTaskId"), index)) states[index] = field("JobState");
            }
        }
    } catch (const IoError&) {}
    bool anyActive = false;
    if (const auto accounted = sacctStates(jobId, anyActive)) {
        for (const auto& [index, state] : *accounted) states.emplace(index, state);
    }
    return states;
}

std::optional<std::string> batchScript(const std::string& jobId)
{
    try {
        const ProcessResult r = runProcess({"scontrol", "write", "batch_script", jobId, "-"});
        if (r.exitCode == 0 && !r.out.empty()) return r.out;
    } catch (const IoError&) {}
    return std::nullopt;
}

void cancelJob(const std::string& jobId)
{
    const ProcessResult r = runProcess({"scancel", jobId});
    if (r.exitCode != 0) throw IoError("scancel " + jobId + " failed: " + oneLine(r.err.empty() ? r.out : r.err));
}

std::optional<std::string> permanentPendingReason(const std::string& reason)
{
    static const std::pair<const char*, const char*> kNever[] = {
        {"PartitionConfig",
         "the request exceeds what the partition's nodes have (more CPUs or memory a task than any "
         "node, or a partition the job may not use); lower --cpus-per-task or choose another "
         "--partition"},
        {"BadConstraints", "no node has what the job asks for"},
        {"PartitionNodeLimit", "the job asks for more nodes than the partition allows"},
        {"PartitionTimeLimit", "the time limit exceeds the partition's; lower --time-limit"},
        {"DependencyNeverSatisfied", "a dependency can never be satisfied"},
        {"InvalidAccount", "the account is not valid"},
        {"InvalidQOS", "the QOS is not valid"},
    };
    for (const auto& [name, meaning] : kNever) {
        if (reason == name) return std::string(meaning);
    }
    // Per-job limits of a QOS or an association never change for this job.
    if ((reason.rfind("QOSMax", 0) == 0 || reason.rfind("AssocMax", 0) == 0)
        && reason.find("PerJob") != std::string::npos) {
        return "the job exceeds a per-job limit of its QOS or association";
    }
    return std::nullopt;
}

} // namespace softvdb
