#include "softvdb/pipeline/Frames.h"

#include "softvdb/core/Error.h"

#include <string>

namespace softvdb {

std::vector<int> selectFrames(const Scene& scene, std::optional<int> frame, std::optional<std::pair<int, int>> range)
{
    if (frame && range) throw InputError("give a frame or a frame range, not both");
    if (frame) {
        scene.keysOfFrame(*frame); // throws for a missing frame
        return {*frame};
    }
    const std::vector<int> all = scene.frameNumbers();
    if (!range) return all;
    if (range->first > range->second) {
        throw InputError("frame range " + std::to_string(range->first) + "-" + std::to_string(range->second)
                         + " is empty");
    }
    if (!scene.animated()) throw InputError(scene.source + " is not animated; it has no frame range");
    std::vector<int> selected;
    for (int n : all)
        if (n >= range->first && n <= range->second) selected.push_back(n);
    if (selected.empty()) {
        throw InputError(scene.source + " has no frames in " + std::to_string(range->first) + "-"
                         + std::to_string(range->second));
    }
    return selected;
}

} // namespace softvdb
