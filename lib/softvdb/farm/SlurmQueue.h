#pragma once
/// @file SlurmQueue.h
/// @brief What Slurm says of jobs: squeue for the tasks pending or running,
/// scontrol and sacct for those that ended, scancel. A failed query is never
/// taken for an answer: squeue is retried, and scontrol and sacct asked,
/// before anything is decided; a task is gone only when Slurm says so.

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace softvdb {

/// One array task (or a job that is no array: index -1) as squeue lists it.
struct SlurmTask
{
    std::string arrayJob; ///< the array's job id
    int index = -1;       ///< the task's array index
    std::string state;    ///< PENDING, RUNNING, CONFIGURING, COMPLETING …
    std::string reason;   ///< why it is pending ("Resources", "PartitionConfig" …), "None" otherwise
    std::string comment;  ///< the job's --comment
};

/// How long and how often to ask again when Slurm does not answer.
struct SlurmPatience
{
    double seconds = 300.0; ///< give up (IoError) after this long without an answer
    double firstWait = 1.0; ///< seconds before the first retry; doubling, at most 15
    /// Told of each failed query (the command and its message) before a retry.
    std::function<void(const std::string& what)> retrying;
};

/// The pending and running tasks of job `jobId` (empty: none left, or a job
/// Slurm no longer knows). Throws IoError when squeue, scontrol and sacct
/// all fail for `patience.seconds`.
std::vector<SlurmTask> activeTasks(const std::string& jobId, const SlurmPatience& patience = {});

/// The pending and running tasks of every job of this user.
std::vector<SlurmTask> userActiveTasks(const SlurmPatience& patience = {});

/// Each ended task's final state by index (COMPLETED, FAILED, CANCELLED,
/// TIMEOUT, OUT_OF_MEMORY, NODE_FAIL …), from scontrol while the controller
/// remembers the job, else from sacct where accounting runs; what neither
/// knows is missing from the map.
std::map<int, std::string> endedTaskStates(const std::string& jobId);

/// The batch script Slurm holds for job `jobId` (scontrol write
/// batch_script), or nothing when it does not say.
std::optional<std::string> batchScript(const std::string& jobId);

/// Cancels every task of job `jobId`; throws IoError with scancel's message.
void cancelJob(const std::string& jobId);

/// What a pending reason that Slurm never lifts by itself means (the request
/// exceeds the partition, an invalid account …), or nothing for a reason
/// that passes (Resources, Priority, JobHeldUser …).
std::optional<std::string> permanentPendingReason(const std::string& reason);

} // namespace softvdb
