#include "softvdb/farm/SlurmFarm.h"

#include "softvdb/core/AtomicFile.h"
#include "softvdb/core/Error.h"
#include "softvdb/core/FramePattern.h"
#include "softvdb/core/Identifiers.h"
#include "softvdb/core/InputFile.h"
#include "softvdb/core/SharedFolder.h"
#include "softvdb/core/Text.h"
#include "softvdb/core/Version.h"
#include "softvdb/farm/Process.h"
#include "softvdb/farm/SlurmQueue.h"

#include <fmt/format.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

namespace softvdb {

namespace {
namespace fs = std::filesystem;

/// A word for bash: single-quoted, with embedded quotes closed and escaped.
/// Control characters never get here (refuseControl).
std::string shellQuote(const std::string& word)
{
    std::string quoted = "'";
    for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

/// A value bound for the script: no control character may reach it, not
/// even in a comment (a line break there starts a command).
void refuseControl(const std::string& what, const std::string& value)
{
    for (const char c : value) {
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
            throw InputError("farm: " + what + " '" + escapeControl(value)
                             + "' holds a control character (a line break, a tab …), which a batch script cannot "
                               "carry; rename it");
        }
    }
}

/// Why other users could rename or replace a folder on the way to `path`
/// (an absolute, resolved folder), or "" if none can: a folder they may
/// write that has no sticky bit lets them swap the entries in it, and
/// Slurm opens the task logs by name, following any link put there
/// (othersMayWrite says who counts as others).
std::string replaceableBy(const fs::path& path)
{
    for (fs::path folder = path;; folder = folder.parent_path()) {
        if (othersMayWrite(folder.string()) && !isSticky(folder.string()))
            return folder.string() + " is writable by other users and has no sticky bit";
        if (folder == folder.parent_path()) return {};
    }
}

/// Slurm's partition names, one or a comma-separated list.
bool validPartition(const std::string& text)
{
    static const std::regex kForm("[A-Za-z0-9_.-]+(,[A-Za-z0-9_.-]+)*");
    return std::regex_match(text, kForm);
}

/// sbatch's --time forms: minutes, minutes:seconds, hours:minutes:seconds,
/// days-hours, days-hours:minutes, days-hours:minutes:seconds, or unlimited.
bool validTimeLimit(const std::string& text)
{
    static const std::regex kForm("[0-9]{1,9}(:[0-9]{1,9}){0,2}|[0-9]{1,9}-[0-9]{1,9}(:[0-9]{1,9}){0,2}|"
                                  "[Uu][Nn][Ll][Ii][Mm][Ii][Tt][Ee][Dd]|[Ii][Nn][Ff][Ii][Nn][Ii][Tt][Ee]");
    return std::regex_match(text, kForm);
}

/// A Slurm job name and folder stem: letters, digits, '-', '_', '.'.
std::string stemOf(JobKind kind, const std::string& scenePath)
{
    std::string scene = fs::path(scenePath).stem().string();
    for (char& c : scene) {
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
    }
    return "softvdb-" + std::string(jobKindName(kind)) + "-" + scene;
}

/// The --output value of an #SBATCH line: the literal `path` with its '%'
/// doubled (Slurm's filename patterns expand %A, %a…), then the `pattern`,
/// double-quoted: unquoted, sbatch splits the line at whitespace (and then
/// ignores every directive after it), ends it at a '#' and pairs a "'".
/// The path holds no double quote or backslash (planFarm refuses them).
std::string sbatchOutputPath(const std::string& path, const std::string& pattern)
{
    std::string escaped;
    for (char c : path) {
        if (c == '%') escaped += '%';
        escaped += c;
    }
    return "\"" + escaped + pattern + "\"";
}

/// The batch script of a plan whose submission folder is `folder`.
std::string farmScript(const FarmPlan& plan, const std::string& folder)
{
    const FarmRequest& request = plan.request;
    const FarmSettings& settings = plan.settings;
    std::size_t frames = 0;
    for (const FarmChunk& c : plan.chunks) frames += c.outputs.size();
    std::ostringstream s;
    s << "#!/bin/bash\n"
      << "# softvdb farm: " << jobKindName(request.kind) << " of " << shellQuote(plan.scene) << ", " << frames
      << " frames in " << plan.chunks.size() << " chunks of up to " << settings.chunk << ", " << plan.pending.size()
      << " with missing outputs (softvdb " << kVersion << ")\n"
      << "# Task logs, status files and a copy of this script: " << shellQuote(folder) << "\n"
      << "#SBATCH --job-name=" << plan.name << "\n";
    if (!plan.pending.empty()) {
        s << "#SBATCH --array=0-" << plan.pending.size() - 1;
        if (settings.maxRunning > 0) s << "%" << settings.maxRunning;
        s << "\n";
    }
    s << "#SBATCH --cpus-per-task=" << settings.cpusPerTask << "\n"
      << "#SBATCH --output=" << sbatchOutputPath(folder + "/", "%A_%a.log") << "\n"
      << "#SBATCH --comment=" << plan.comment << "\n";
    if (!settings.partition.empty()) s << "#SBATCH --partition=" << settings.partition << "\n";
    if (!settings.timeLimit.empty()) s << "#SBATCH --time=" << settings.timeLimit << "\n";
    s << "set -u\n";
    s << "# Frames of each array task.\nranges=(";
    for (std::size_t i = 0; i < plan.pending.size(); ++i) {
        const FarmChunk& c = plan.chunks[plan.pending[i]];
        s << (i ? " " : "") << c.firstFrame << "-" << c.lastFrame;
    }
    s << ")\n"
      << "range=${ranges[$SLURM_ARRAY_TASK_ID]}\n"
      << "status=" << shellQuote(folder) << "/\"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}.status\"\n"
      << "echo \"softvdb farm: task $SLURM_ARRAY_TASK_ID of job $SLURM_ARRAY_JOB_ID, frames $range, on "
         "$(hostname)\" >&2\n"
      << shellQuote(plan.executable) << " " << jobKindName(request.kind) << " " << shellQuote(plan.scene) << " "
      << (request.animated ? "--frames \"$range\"" : "--frame \"${range%%-*}\"") << " -o " << shellQuote(plan.output)
      << " --skip-existing --threads " << settings.cpusPerTask;
    for (const std::string& option : request.forwardedOptions) s << " " << shellQuote(option);
    s << "\nrc=$?\n"
      << "# The exit code and this submission's token, through a file that mktemp\n"
      << "# creates exclusively, renamed into place: a task without one did not finish.\n"
      << "tmp=$(mktemp \"$status.XXXXXXXX\") && printf '%s %s\\n' \"$rc\" " << shellQuote(plan.token)
      << " >\"$tmp\" && mv -fT \"$tmp\" \"$status\"\n"
      << "exit $rc\n";
    return s.str();
}

/// The frames of the `ranges=(a-b c-d …)` line of a script softvdb wrote.
std::vector<std::pair<int, int>> scriptRanges(const std::string& script)
{
    std::vector<std::pair<int, int>> ranges;
    std::istringstream in(script);
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("ranges=(", 0) != 0) continue;
        std::istringstream words(line.substr(8, line.find(')') - 8));
        for (std::string w; words >> w;) {
            int a = 0, b = 0;
            if (std::sscanf(w.c_str(), "%d-%d", &a, &b) == 2) ranges.emplace_back(a, b);
        }
    }
    return ranges;
}

/// A status file of this submission: a regular file (no symlink) of this
/// user holding "CODE TOKEN". The exit code, or nothing.
std::optional<int> readStatus(const std::string& path, const std::string& token)
{
    const RegularFile file(path, RegularFile::Symlinks::Refuse);
    struct stat info;
    if (!file.isOpen() || ::fstat(file.fd(), &info) != 0 || info.st_uid != ::geteuid() || file.size() > 64) {
        return std::nullopt;
    }
    std::string text(std::size_t(file.size()), '\0');
    if (!file.readAt(text.data(), text.size(), 0)) return std::nullopt;
    int code = -1;
    char seen[40] = {0};
    if (std::sscanf(text.c_str(), "%d %39s", &code, seen) != 2 || token != seen) return std::nullopt;
    return code;
}

} // namespace

std::string farmComment(JobKind kind, const std::string& resolvedOutputPattern)
{
    return "softvdb:" + std::string(jobKindName(kind)) + ":" + stableHashHex(resolvedOutputPattern);
}

std::string resolvedPath(const std::string& path)
{
    std::error_code ec;
    const fs::path absolute = fs::absolute(path, ec);
    if (ec) return path;
    const fs::path resolved = fs::weakly_canonical(absolute, ec);
    return ec ? absolute.lexically_normal().string() : resolved.string();
}

FarmPlan planFarm(const FarmRequest& request, const FarmSettings& settings)
{
    if (settings.chunk < 1) throw InputError("--chunk must be at least 1 frame");
    if (settings.cpusPerTask < 1) throw InputError("--cpus-per-task must be at least 1");
    if (settings.maxRunning < 0) throw InputError("--max-running must be ≥ 0 (0: no limit)");
    if (request.frames.empty()) throw InputError("no frames to run");
    if (!settings.partition.empty() && !validPartition(settings.partition)) {
        throw InputError("--partition '" + escapeControl(settings.partition)
                         + "' is not a Slurm partition name (letters, digits, '_', '-', '.'; several comma-separated)");
    }
    if (!settings.timeLimit.empty() && !validTimeLimit(settings.timeLimit)) {
        throw InputError("--time-limit '" + escapeControl(settings.timeLimit)
                         + "' is not in one of Slurm's forms: minutes, minutes:seconds, hours:minutes:seconds, "
                           "days-hours, days-hours:minutes, days-hours:minutes:seconds, or unlimited");
    }
    refuseControl("the scene path", request.scenePath);
    refuseControl("the output", request.outputPattern);
    refuseControl("the log folder", settings.logDir);
    refuseControl("the executable", settings.executable);
    for (const std::string& option : request.forwardedOptions) refuseControl("an option after --", option);

    FarmPlan plan;
    plan.kind = request.kind;
    plan.request = request;
    plan.settings = settings;
    plan.output = resolvedPath(request.outputPattern);
    plan.scene = resolvedPath(request.scenePath);
    plan.executable = resolvedPath(settings.executable.empty() ? currentExecutable() : settings.executable);
    plan.logDir =
        resolvedPath(settings.logDir.empty() ? fs::path(plan.output).parent_path().string() : settings.logDir);
    // Resolved, a path takes the current folder and the links on its way,
    // whose names were not checked above: a line break in any of them would
    // start a command in the script.
    refuseControl("the executable, resolved,", plan.executable);
    refuseControl("the output, resolved,", plan.output);
    refuseControl("the scene path, resolved,", plan.scene);
    refuseControl("the log folder, resolved,", plan.logDir);
    std::error_code ec;
    if (!fs::is_directory(plan.logDir, ec)) {
        throw InputError("log folder " + plan.logDir
                         + (fs::exists(plan.logDir, ec) ? " is not a folder" : " does not exist"));
    }
    if (const std::string why = replaceableBy(plan.logDir); !why.empty()) {
        throw InputError("farm: the task logs would go under " + plan.logDir + ", but " + why
                         + ": another user could swap a folder there for a link and have Slurm write the logs "
                           "through it; give --log-dir a folder only you can write (e.g. mkdir -m 700 "
                           "~/softvdb-logs), or set the sticky bit on the shared one (chmod +t)");
    }
    if (plan.logDir.find_first_of("\"\\") != std::string::npos) {
        throw InputError("log folder " + plan.logDir
                         + " holds a character an #SBATCH line cannot carry (\" or \\); choose another with --log-dir");
    }
    plan.name = stemOf(request.kind, request.scenePath);
    plan.comment = farmComment(request.kind, plan.output);
    plan.token = randomHex(16);

    // Chunks of consecutive frames in frame order: a range a-b then selects
    // exactly the chunk's frames. A frame another job renders ends a chunk,
    // so no range covers it.
    const auto busy = [&](int frame) {
        return std::any_of(request.busyRanges.begin(), request.busyRanges.end(),
                           [&](const std::pair<int, int>& r) { return frame >= r.first && frame <= r.second; });
    };
    std::vector<int> frames = request.frames;
    std::sort(frames.begin(), frames.end());
    FarmChunk chunk;
    const auto close = [&] {
        if (chunk.outputs.empty()) return;
        if (chunk.missing > 0) plan.pending.push_back(plan.chunks.size());
        plan.chunks.push_back(std::move(chunk));
        chunk = FarmChunk();
    };
    for (const int frame : frames) {
        if (busy(frame)) {
            close();
            continue;
        }
        if (chunk.outputs.empty()) chunk.firstFrame = frame;
        chunk.lastFrame = frame;
        chunk.outputs.push_back(expandFramePattern(plan.output, frame));
        const bool present = fs::exists(fs::symlink_status(chunk.outputs.back(), ec));
        if (!present || !outputIsWhole(request.kind, chunk.outputs.back())) ++chunk.missing;
        if (chunk.outputs.size() == std::size_t(settings.chunk)) close();
    }
    close();
    plan.script = farmScript(plan, plan.logDir + "/" + plan.name + "-XXXXXXXX");
    return plan;
}

BusyFrames findBusyFrames(JobKind kind, const std::string& outputPattern)
{
    const std::string comment = farmComment(kind, resolvedPath(outputPattern));
    std::map<std::string, std::vector<int>> indices; // job → its active task indices
    for (const SlurmTask& task : userActiveTasks()) {
        if (task.comment == comment) indices[task.arrayJob].push_back(task.index);
    }
    BusyFrames busy;
    for (const auto& [job, tasks] : indices) {
        const std::optional<std::string> script = batchScript(job);
        if (!script) {
            throw InputError("job " + job
                             + " renders these outputs and is pending or running, but Slurm does not show "
                               "its script, so its frames are unknown; wait for it, or cancel it with scancel "
                             + job);
        }
        const std::vector<std::pair<int, int>> ranges = scriptRanges(*script);
        for (const int index : tasks) {
            if (index >= 0 && std::size_t(index) < ranges.size()) busy.ranges.push_back(ranges[std::size_t(index)]);
        }
        busy.jobs.push_back(job);
    }
    return busy;
}

void checkFarmTargets(const std::string& outputPattern, const std::string& executable)
{
    const fs::path output = resolvedPath(outputPattern);
    std::error_code ec;
    if (!fs::is_directory(output.parent_path(), ec)) {
        throw InputError("farm: the output folder " + output.parent_path().string()
                         + " does not exist; every task would fail (make it first)");
    }
    const std::string program = resolvedPath(executable.empty() ? currentExecutable() : executable);
    if (!fs::is_regular_file(program, ec) || ::access(program.c_str(), X_OK) != 0) {
        throw InputError("farm: --executable " + program + " is not an executable file; every task would fail");
    }
}

bool slurmAvailable() { return onPath("sbatch"); }

std::string farmTaskLog(const FarmPlan& plan, const std::string& jobId, std::size_t task)
{
    return plan.submissionDir + "/" + jobId + "_" + std::to_string(task) + ".log";
}

std::string farmTaskStatus(const FarmPlan& plan, const std::string& jobId, std::size_t task)
{
    return plan.submissionDir + "/" + jobId + "_" + std::to_string(task) + ".status";
}

std::string submitFarm(FarmPlan& plan)
{
    if (plan.pending.empty()) throw InputError("nothing to submit: every output exists");
    // The submission's own folder, made exclusively (mkdir never follows a
    // planted name) and writable by this user alone (0755 under the umask).
    for (int attempt = 0; plan.submissionDir.empty(); ++attempt) {
        const std::string folder = plan.logDir + "/" + plan.name + "-" + randomHex(8);
        if (::mkdir(folder.c_str(), 0755) == 0) {
            plan.submissionDir = folder;
        } else if (errno != EEXIST || attempt == 100) {
            throw IoError("cannot make the submission folder " + folder + ": " + std::strerror(errno));
        }
    }
    plan.script = farmScript(plan, plan.submissionDir);
    {
        AtomicFile copy(plan.submissionDir + "/job.sbatch");
        copy.write(plan.script.data(), plan.script.size());
        copy.commit();
    }
    // On standard input: sbatch reads what was planned, and no file of a
    // shared folder can be swapped under it.
    const ProcessResult r = runProcess({"sbatch", "--parsable"}, plan.script);
    std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
    if (r.exitCode != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
        std::string why = r.err.empty() ? r.out : r.err;
        while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) why.pop_back();
        std::replace(why.begin(), why.end(), '\n', ' ');
        throw IoError("sbatch refused the script (a copy is in " + plan.submissionDir + "/job.sbatch; exit "
                      + std::to_string(r.exitCode) + "): " + why);
    }
    return id;
}

FarmOutcome waitForFarm(const FarmPlan& plan, const std::string& jobId, const FarmWaitEvents& events)
{
    FarmOutcome outcome;
    outcome.tasks = plan.pending.size();
    SlurmPatience patience;
    patience.retrying = events.retrying;
    std::string reported;
    for (;;) {
        const std::vector<SlurmTask> active = activeTasks(jobId, patience);
        std::size_t running = 0, pending = 0;
        std::set<std::string> reasons;
        for (const SlurmTask& task : active) {
            if (task.state != "PENDING") {
                ++running;
                continue;
            }
            ++pending;
            if (task.reason != "None") reasons.insert(task.reason);
            if (const std::optional<std::string> never = permanentPendingReason(task.reason)) {
                std::string cancelled = "the job was cancelled";
                try {
                    cancelJob(jobId);
                } catch (const IoError& e) {
                    cancelled = std::string("cancelling it failed: ") + e.what();
                }
                throw InputError("job " + jobId + ": Slurm will never run task " + std::to_string(task.index) + ": "
                                 + task.reason + ": " + *never + "; " + cancelled);
            }
        }
        std::string why;
        for (const std::string& r : reasons) why += (why.empty() ? "" : ", ") + r;
        const std::size_t finished = outcome.tasks - std::min(outcome.tasks, active.size());
        const std::string now = fmt::format("{} {} {} {}", finished, running, pending, why);
        if (events.progress && now != reported) events.progress(finished, running, pending, why);
        reported = now;
        if (active.empty()) break;
        std::this_thread::sleep_for(std::chrono::seconds(2));
    }
    std::optional<std::map<int, std::string>> ended; // asked once, for tasks without a status
    for (std::size_t t = 0; t < outcome.tasks; ++t) {
        const FarmChunk& chunk = plan.chunks[plan.pending[t]];
        const std::string log = farmTaskLog(plan, jobId, t);
        const std::optional<int> code = readStatus(farmTaskStatus(plan, jobId, t), plan.token);
        if (!code) {
            if (!ended) ended = endedTaskStates(jobId);
            const auto state = ended->find(int(t));
            outcome.failures.push_back(
                {chunk.firstFrame, chunk.lastFrame, log,
                 state == ended->end() ? "no status (cancelled or killed)" : "no status; Slurm says " + state->second});
            continue;
        }
        if (*code != 0) {
            outcome.failures.push_back({chunk.firstFrame, chunk.lastFrame, log, "exit code " + std::to_string(*code)});
            continue;
        }
        for (const std::string& output : chunk.outputs) {
            if (!outputIsWhole(plan.kind, output)) {
                outcome.failures.push_back({chunk.firstFrame, chunk.lastFrame, log,
                                            "exit code 0, but " + output + " is missing or not whole"});
                break;
            }
        }
    }
    return outcome;
}

} // namespace softvdb
