#include "softvdb/pipeline/Sequence.h"

#include <chrono>

namespace softvdb {

void runSequence(const std::vector<FrameJob>& jobs, const RunSettings& run, const SequenceEvents& events)
{
    using Clock = std::chrono::steady_clock;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
        if (events.started) events.started(i, jobs.size(), jobs[i]);
        const auto start = Clock::now();
        const JobResult result = runJob(jobs[i], run);
        const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
        if (events.finished) events.finished(jobs[i], result, seconds);
    }
}

} // namespace softvdb
