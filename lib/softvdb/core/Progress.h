#pragma once
/// @file Progress.h
/// @brief What every stage that does work sized by its input is given: the
/// memory limit it must stay under and where to report progress.

#include <functional>
#include <string>

namespace softvdb {

/// Reports progress of long work: a stage name and the fraction done in [0, 1].
/// Called from the thread that started the work, never from a worker.
using ProgressFn = std::function<void(const std::string& stage, double fraction)>;

/// The settings shared by every job and stage.
struct RunSettings
{
    /// Refuse (MemoryLimitError) work whose estimate exceeds this many bytes;
    /// 0 means three quarters of the machine's physical memory.
    double maxMemoryBytes = 0.0;
    /// Refuse (InputError) a render whose estimated rays exceed this; 0
    /// means kDefaultMaxRays.
    double maxRays = 0.0;
    ProgressFn progress; ///< may be empty

    void report(const std::string& stage, double fraction) const
    {
        if (progress) progress(stage, fraction);
    }
};

} // namespace softvdb
