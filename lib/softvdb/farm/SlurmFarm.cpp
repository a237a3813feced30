#include "softvdb/farm/SlurmFarm.h"

#include "softvdb/core/AtomicFile.h"
#include "softvdb/core/Error.h"
#include "softvdb/core/FramePattern.h"
#include "softvdb/core/Version.h"
#include "softvdb/farm/Process.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace softvdb {

namespace {
namespace fs = std::filesystem;

/// A word for bash: single-quoted, with embedded quotes closed and escaped.
std::string shellQuote(const std::string& word)
{
    std::string quoted = "'";
    for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

std::string absolute(const std::string& path)
{
    std::error_code ec;
    const fs::path p = fs::absolute(path, ec);
    return ec ? path : p.lexically_normal().string();
}

/// A Slurm job name and file stem: letters, digits, '-', '_', '.'.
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

std::string readStatus(const std::string& path, bool& found)
{
    std::ifstream in(path);
    found = bool(in);
    std::string line;
    if (in) std::getline(in, line);
    return line;
}

} // namespace

FarmPlan planFarm(const FarmRequest& request, const FarmSettings& settings)
{
    if (settings.chunk < 1) throw InputError("--chunk must be at least 1 frame");
    if (settings.cpusPerTask < 1) throw InputError("--cpus-per-task must be at least 1");
    if (settings.maxRunning < 0) throw InputError("--max-running must be ≥ 0 (0: no limit)");
    if (request.frames.empty()) throw InputError("no frames to run");

    FarmPlan plan;
    const std::string output = absolute(request.outputPattern);
    const std::string scene = absolute(request.scenePath);
    plan.logDir = absolute(settings.logDir.empty() ? fs::path(output).parent_path().string() : settings.logDir);
    std::error_code ec;
    if (!fs::is_directory(plan.logDir, ec)) throw InputError("log folder " + plan.logDir + " does not exist");
    if (plan.logDir.find_first_of("\"\\\n\r") != std::string::npos) {
        throw InputError("log folder " + plan.logDir
                         + " holds a character an #SBATCH line cannot carry (\", \\ or a line break); choose another with --log-dir");
    }
    plan.name = stemOf(request.kind, request.scenePath);
    plan.scriptPath = (fs::path(plan.logDir) / (plan.name + ".sbatch")).string();

    // Chunks of consecutive frames in frame order: a range a-b then selects
    // exactly the chunk's frames.
    std::vector<int> frames = request.frames;
    std::sort(frames.begin(), frames.end());
    for (std::size_t i = 0; i < frames.size(); i += std::size_t(settings.chunk)) {
        FarmChunk chunk;
        const std::size_t end = std::min(frames.size(), i + std::size_t(settings.chunk));
        chunk.firstFrame = frames[i];
        chunk.lastFrame = frames[end - 1];
        for (std::size_t f = i; f < end; ++f) {
            chunk.outputs.push_back(expandFramePattern(output, frames[f]));
            if (!fs::is_regular_file(chunk.outputs.back(), ec)) ++chunk.missing;
        }
        if (chunk.missing > 0) plan.pending.push_back(plan.chunks.size());
        plan.chunks.push_back(std::move(chunk));
    }

    const std::string executable = absolute(settings.executable.empty() ? currentExecutable() : settings.executable);
    std::ostringstream s;
    s << "#!/bin/bash\n"
      << "# " << jobKindName(request.kind) << " of " << scene << ": " << frames.size() << " frames in "
      << plan.chunks.size() << " chunks of up to " << settings.chunk << ", " << plan.pending.size()
      << " with missing outputs (written by softvdb " << kVersion << " farm)\n"
      << "#SBATCH --job-name=" << plan.name << "\n";
    if (!plan.pending.empty()) {
        s << "#SBATCH --array=0-" << plan.pending.size() - 1;
        if (settings.maxRunning > 0) s << "%" << settings.maxRunning;
        s << "\n";
    }
    s << "#SBATCH --cpus-per-task=" << settings.cpusPerTask << "\n"
      << "#SBATCH --output=" << sbatchOutputPath(plan.logDir + "/" + plan.name, "-%A_%a.log") << "\n";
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
      << "status=" << shellQuote(plan.logDir + "/" + plan.name)
      << "-${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}.status\n"
      << "echo \"softvdb farm: task $SLURM_ARRAY_TASK_ID of job $SLURM_ARRAY_JOB_ID, frames $range, on "
         "$(hostname)\" >&2\n"
      << shellQuote(executable) << " " << jobKindName(request.kind) << " " << shellQuote(scene) << " "
      << (request.animated ? "--frames \"$range\"" : "--frame \"${range%%-*}\"") << " -o " << shellQuote(output)
      << " --skip-existing --threads " << settings.cpusPerTask;
    for (const std::string& option : request.forwardedOptions) s << " " << shellQuote(option);
    s << "\nrc=$?\n"
      << "# The exit code, written whole: a task without this file did not finish.\n"
      << "printf '%s\\n' \"$rc\" >\"$status.tmp\" && mv -f \"$status.tmp\" \"$status\"\n"
      << "exit $rc\n";
    plan.script = s.str();
    return plan;
}

bool slurmAvailable() { return onPath("sbatch"); }

std::string farmTaskLog(const FarmPlan& plan, const std::string& jobId, std::size_t task)
{
    return plan.logDir + "/" + plan.name + "-" + jobId + "_" + std::to_string(task) + ".log";
}

std::string farmTaskStatus(const FarmPlan& plan, const std::string& jobId, std::size_t task)
{
    return plan.logDir + "/" + plan.name + "-" + jobId + "_" + std::to_string(task) + ".status";
}

std::string submitFarm(const FarmPlan& plan)
{
    if (plan.pending.empty()) throw InputError("nothing to submit: every output exists");
    {
        AtomicFile file(plan.scriptPath);
        file.write(plan.script.data(), plan.script.size());
        file.commit();
    }
    const ProcessResult r = runProcess({"sbatch", "--parsable", plan.scriptPath});
    std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
    if (r.exitCode != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
        std::string why = r.err.empty() ? r.out : r.err;
        while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) why.pop_back();
        std::replace(why.begin(), why.end(), '\n', ' ');
        throw IoError("sbatch refused " + plan.scriptPath + " (exit " + std::to_string(r.exitCode) + "): " + why);
    }
    return id;
}

FarmOutcome waitForFarm(const FarmPlan& plan, const std::string& jobId,
                        const std::function<void(std::size_t, std::size_t)>& progress)
{
    FarmOutcome outcome;
    outcome.tasks = plan.pending.size();
    const auto finishedCount = [&] {
        std::size_t n = 0;
        std::error_code ec;
        for (std::size_t t = 0; t < outcome.tasks; ++t) n += fs::exists(farmTaskStatus(plan, jobId, t), ec);
        return n;
    };
    std::size_t reported = std::size_t(-1);
    for (;;) {
        // squeue lists the array's tasks that are pending or running; none
        // left (or a job Slurm has forgotten) means the array has ended.
        const ProcessResult q = runProcess({"squeue", "-h", "-r", "-j", jobId, "-o", "%i"});
        const bool ended = q.exitCode != 0 || q.out.find_first_not_of(" \n") == std::string::npos;
        const std::size_t finished = finishedCount();
        if (progress && finished != reported) progress(finished, outcome.tasks);
        reported = finished;
        if (ended) break;
        std::this_thread::sleep_for(std::chrono::seconds(1));
    }
    for (std::size_t t = 0; t < outcome.tasks; ++t) {
        const FarmChunk& chunk = plan.chunks[plan.pending[t]];
        bool found = false;
        const std::string status = readStatus(farmTaskStatus(plan, jobId, t), found);
        if (found && status == "0") continue;
        outcome.failures.push_back({chunk.firstFrame, chunk.lastFrame, farmTaskLog(plan, jobId, t),
                                    found ? "exit code " + status : "no status (cancelled or killed)"});
    }
    return outcome;
}

} // namespace softvdb
