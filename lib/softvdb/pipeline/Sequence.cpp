#include "softvdb/pipeline/Sequence.h"

#include <chrono>
#include <filesystem>

namespace softvdb {

SequenceReport runSequence(const std::vector<FrameJob>& jobs, const RunSettings& run, const SequenceSettings& settings,
                           const SequenceEvents& events)
{
    using Clock = std::chrono::steady_clock;
    SequenceReport report;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
        std::error_code ec;
        if (settings.skipExisting && std::filesystem::exists(std::filesystem::symlink_status(jobs[i].output, ec))) {
            if (outputIsWhole(jobs[i].kind, jobs[i].output)) {
                ++report.skipped;
                if (events.skipped) events.skipped(jobs[i]);
                continue;
            }
            ++report.redone;
            if (events.redoing) events.redoing(jobs[i]);
        }
        if (events.started) events.started(i, jobs.size(), jobs[i]);
        const auto start = Clock::now();
        const JobResult result = runJob(jobs[i], run);
        const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
        ++report.written;
        if (events.finished) events.finished(jobs[i], result, seconds);
    }
    return report;
}

} // namespace softvdb
