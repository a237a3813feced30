#pragma once
/// @file SlurmFarm.h
/// @brief Frame jobs on a Slurm cluster: the selected frames split into
/// chunks of consecutive frames, one Slurm job array with a task per chunk,
/// each task running this program's own sequence loop on its chunk with
/// --skip-existing. Slurm does the scheduling; this file only writes the
/// batch script, submits it with sbatch and watches it with squeue.
///
/// Resuming is by outputs: a chunk whose files all exist is not submitted
/// again, and a task skips the frames of its chunk that exist, so the same
/// command after a failure or a cancel redoes only the missing frames. Each
/// task leaves a status file with its exit code; a task without one (killed,
/// cancelled while pending) counts as failed.

#include "softvdb/pipeline/Job.h"

#include <functional>
#include <string>
#include <vector>

namespace softvdb {

struct FarmSettings
{
    int chunk = 1;                ///< consecutive frames per array task (≥ 1)
    int maxRunning = 0;           ///< tasks running at once; 0: as many as Slurm allows
    int cpusPerTask = 1;          ///< Slurm's --cpus-per-task, and the task's --threads
    std::string partition;        ///< empty: the cluster's default partition
    std::string timeLimit;        ///< per task, in Slurm's format (e.g. 30, 1:00:00); empty: the partition's
    std::string logDir;           ///< the script, task logs and status files; empty: the output's folder
    std::string executable;       ///< the softvdb the tasks run; empty: this program itself
};

/// What to run: a subcommand over frames of a scene, as the command line
/// would, plus the options given after `--` (passed on as they are).
struct FarmRequest
{
    JobKind kind = JobKind::Render;
    std::string scenePath;                     ///< as given; made absolute
    std::string outputPattern;                 ///< as given; made absolute
    std::vector<int> frames;                   ///< the selected frames
    bool animated = true;                      ///< false: a still scene (frame 0 only)
    std::vector<std::string> forwardedOptions; ///< after `--`
};

struct FarmChunk
{
    int firstFrame = 0, lastFrame = 0;  ///< inclusive range of frame numbers
    std::vector<std::string> outputs;   ///< one per frame of the chunk
    std::size_t missing = 0;            ///< outputs that do not exist yet
};

struct FarmPlan
{
    std::vector<FarmChunk> chunks;      ///< every chunk of the selected frames
    std::vector<std::size_t> pending;   ///< chunks with missing outputs; array task i runs chunks[pending[i]]
    std::string logDir;                 ///< absolute
    std::string name;                   ///< job name and file stem, e.g. softvdb-render-crawl
    std::string scriptPath;             ///< logDir/name.sbatch
    std::string script;                 ///< the batch script's text
};

/// Splits the frames into chunks, finds what is missing and writes the
/// script text (nothing is written to disk). Throws InputError for bad
/// settings (chunk < 1, a log folder that does not exist …).
FarmPlan planFarm(const FarmRequest& request, const FarmSettings& settings);

/// Whether sbatch is installed here.
bool slurmAvailable();

/// Writes the script (atomically) and submits it with sbatch; returns the
/// job id. Throws IoError with sbatch's own message when it refuses.
std::string submitFarm(const FarmPlan& plan);

struct FarmTaskFailure
{
    int firstFrame = 0, lastFrame = 0;
    std::string log;      ///< the task's log file
    std::string reason;   ///< "exit code 1", "no status (cancelled or killed)"
};

struct FarmOutcome
{
    std::size_t tasks = 0;
    std::vector<FarmTaskFailure> failures;
};

/// Blocks until no task of the array is pending or running (polling squeue
/// about once a second), then reads each task's status file. `progress` is
/// called when the count of finished tasks changes.
FarmOutcome waitForFarm(const FarmPlan& plan, const std::string& jobId,
                        const std::function<void(std::size_t finished, std::size_t tasks)>& progress = {});

/// The log and status files of array task `task` of job `jobId`.
std::string farmTaskLog(const FarmPlan& plan, const std::string& jobId, std::size_t task);
std::string farmTaskStatus(const FarmPlan& plan, const std::string& jobId, std::size_t task);

} // namespace softvdb
