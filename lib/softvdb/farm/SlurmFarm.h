#pragma once
/// @file SlurmFarm.h
/// @brief Frame jobs on a Slurm cluster: the selected frames split into
/// chunks of consecutive frames, one Slurm job array with a task per chunk,
/// each task running this program's own sequence loop on its chunk with
/// --skip-existing. Slurm does the scheduling; this file writes the batch
/// script, submits it and reads back what the tasks did.
///
/// The script is data, not code: every value in it is single-quoted for
/// bash, values with control characters are refused, and partitions and
/// time limits must have Slurm's forms. sbatch reads it on standard input,
/// so no file can be swapped under it.
///
/// Each submission gets a folder of its own in the log folder, made
/// exclusively (`NAME-XXXXXXXX`, never group- or world-writable): the task
/// logs, the status files and a copy of the script go there, so nothing
/// another user of a shared log folder planted is written through or read.
/// A task writes its status (exit code and the submission's token) through
/// a file mktemp creates, renamed into place.
///
/// Resuming is by outputs: a chunk whose files are all whole is not
/// submitted again, and a task skips the frames of its chunk that are whole,
/// so the same command after a failure or a cancel redoes only the missing
/// frames. Frames that a pending or running job of the same outputs covers
/// are left to it.

#include "softvdb/pipeline/Job.h"

#include <functional>
#include <string>
#include <vector>

namespace softvdb {

struct FarmSettings
{
    int chunk = 1;          ///< consecutive frames per array task (≥ 1)
    int maxRunning = 0;     ///< tasks running at once; 0: as many as Slurm allows
    int cpusPerTask = 1;    ///< Slurm's --cpus-per-task, and the task's --threads
    std::string partition;  ///< empty: the cluster's default; else names, comma-separated
    std::string timeLimit;  ///< per task, in Slurm's forms (30, 1:00:00, 2-12 …); empty: the partition's
    std::string logDir;     ///< where each submission's folder goes; empty: the output's folder
    std::string executable; ///< the softvdb the tasks run; empty: this program itself
};

/// What to run: a subcommand over frames of a scene, as the command line
/// would, plus the options given after `--` (passed on as they are).
struct FarmRequest
{
    JobKind kind = JobKind::Render;
    std::string scenePath;                       ///< as given; resolved as the kernel does
    std::string outputPattern;                   ///< as given; resolved as the kernel does
    std::vector<int> frames;                     ///< the selected frames
    bool animated = true;                        ///< false: a still scene (frame 0 only)
    std::vector<std::string> forwardedOptions;   ///< after `--`
    std::vector<std::pair<int, int>> busyRanges; ///< frame ranges other jobs of the same outputs render: left out
};

struct FarmChunk
{
    int firstFrame = 0, lastFrame = 0; ///< inclusive range of frame numbers
    std::vector<std::string> outputs;  ///< one per frame of the chunk
    std::size_t missing = 0;           ///< outputs that are absent or not whole
};

struct FarmPlan
{
    JobKind kind = JobKind::Render;
    std::vector<FarmChunk> chunks;    ///< every chunk of the selected frames that nobody else renders
    std::vector<std::size_t> pending; ///< chunks with missing outputs; array task i runs chunks[pending[i]]
    std::string logDir;               ///< resolved
    std::string name;                 ///< job name and folder stem, e.g. softvdb-render-crawl
    std::string comment;              ///< the job's --comment: softvdb, the kind and the outputs' hash
    std::string token;                ///< random, in every status this submission's tasks write
    std::string submissionDir;        ///< the submission's own folder; empty before submitFarm
    std::string script;               ///< the batch script's text (with a placeholder folder before submitFarm)

    // What the script runs, resolved.
    FarmRequest request;
    FarmSettings settings;
    std::string scene, output, executable;
};

/// The Slurm comment that marks the jobs of one output pattern (resolved):
/// `softvdb:KIND:HASH`.
std::string farmComment(JobKind kind, const std::string& resolvedOutputPattern);

/// A path resolved as the kernel will resolve it on the nodes: absolute,
/// with every symlink and `..` of its existing part followed.
std::string resolvedPath(const std::string& path);

/// Splits the frames into chunks, finds what is missing and writes the
/// script text (nothing is written to disk). Throws InputError for bad
/// settings (chunk < 1, a partition or time limit Slurm would not read, a
/// value with control characters, a log folder that does not exist …).
FarmPlan planFarm(const FarmRequest& request, const FarmSettings& settings);

/// The frame ranges that pending or running tasks of this user's jobs
/// render to the same outputs (found by the jobs' comment, their ranges read
/// from the script Slurm holds), with those jobs' ids. Throws InputError
/// when such a job's script cannot be read (its frames are unknown).
struct BusyFrames
{
    std::vector<std::pair<int, int>> ranges;
    std::vector<std::string> jobs;
};
BusyFrames findBusyFrames(JobKind kind, const std::string& outputPattern);

/// What would fail on every node, refused here: an output folder that does
/// not exist, an executable (given, or this program) that is not an
/// executable file. Throws InputError.
void checkFarmTargets(const std::string& outputPattern, const std::string& executable);

/// Whether sbatch is installed here.
bool slurmAvailable();

/// Makes the submission's folder, keeps a copy of the script there and
/// submits the script on sbatch's standard input; returns the job id.
/// Throws IoError with sbatch's own message when it refuses.
std::string submitFarm(FarmPlan& plan);

struct FarmTaskFailure
{
    int firstFrame = 0, lastFrame = 0;
    std::string log;    ///< the task's log file
    std::string reason; ///< "exit code 1", "no status (Slurm says CANCELLED)", "… is not whole"
};

struct FarmOutcome
{
    std::size_t tasks = 0;
    std::vector<FarmTaskFailure> failures;
};

/// What waitForFarm tells as it waits.
struct FarmWaitEvents
{
    /// The counts changed: tasks finished, running and pending (with the
    /// pending tasks' reasons, comma-separated).
    std::function<void(std::size_t finished, std::size_t running, std::size_t pending, const std::string& reasons)>
        progress;
    /// Slurm did not answer; it is asked again.
    std::function<void(const std::string& what)> retrying;
};

/// Blocks until no task of the array is pending or running (polling squeue
/// about every two seconds), then reads each task's status and checks its
/// outputs. Throws InputError, after cancelling the job, when Slurm says it
/// will never run a task (and why); IoError when Slurm does not answer.
FarmOutcome waitForFarm(const FarmPlan& plan, const std::string& jobId, const FarmWaitEvents& events = {});

/// The log and status files of array task `task` of job `jobId`.
std::string farmTaskLog(const FarmPlan& plan, const std::string& jobId, std::size_t task);
std::string farmTaskStatus(const FarmPlan& plan, const std::string& jobId, std::size_t task);

} // namespace softvdb
