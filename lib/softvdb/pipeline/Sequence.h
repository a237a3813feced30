#pragma once
/// @file Sequence.h
/// @brief Runs a list of frame jobs in order, one after another: the loop
/// behind every command that writes frames, locally or in a farm task.

#include "softvdb/core/Progress.h"
#include "softvdb/pipeline/Job.h"

#include <cstddef>
#include <functional>
#include <vector>

namespace softvdb {

struct SequenceSettings
{
    /// Skip a job whose output file exists and is whole (outputIsWhole).
    /// Outputs are renamed into place only when whole (AtomicFile), so a
    /// killed or failed run resumes where it stopped; a file that is not
    /// whole (a failed copy, a `touch`, a planted symlink) is redone.
    bool skipExisting = false;
};

/// Called from the thread that runs the sequence; any may be empty.
struct SequenceEvents
{
    /// Before job `index` of `count` starts.
    std::function<void(std::size_t index, std::size_t count, const FrameJob& job)> started;
    /// After it wrote its file, with the wall-clock seconds it took.
    std::function<void(const FrameJob& job, const JobResult& result, double seconds)> finished;
    /// For a job left out because its file exists (SequenceSettings::skipExisting).
    std::function<void(const FrameJob& job)> skipped;
    /// For a job whose existing file is not whole and is made again.
    std::function<void(const FrameJob& job)> redoing;
};

/// What a sequence did.
struct SequenceReport
{
    std::size_t written = 0;
    std::size_t skipped = 0;
    std::size_t redone = 0; ///< of the written, those that replaced a file that was not whole
};

/// Runs the jobs in order; throws the first job's error, after which the
/// remaining jobs do not run (the files already written stay).
SequenceReport runSequence(const std::vector<FrameJob>& jobs, const RunSettings& run,
                           const SequenceSettings& settings = {}, const SequenceEvents& events = {});

} // namespace softvdb
