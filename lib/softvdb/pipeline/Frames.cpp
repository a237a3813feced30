#include "softvdb/pipeline/Frames.h"

#include "softvdb/core/Error.h"
#include "softvdb/pipeline/ParticleScene.h"

#include <string>

namespace softvdb {

std::vector<int> selectFrames(const Scene& scene, std::optional<int> frame, std::optional<std::pair<int, int>> range)
{
    if (frame && range) throw InputError("give a frame or a frame range, not both");
    // Output names take the number as digits: a negative one has no name.
    if ((frame && *frame < 0) || (range && range->first < 0)) {
        throw InputError("frame numbers are 0 or more, got " + std::to_string(frame ? *frame : range->first));
    }
    if (frame) {
        // A still scene's one frame is 0: another number would name an
        // output after a frame the scene does not have.
        if (!scene.animated() && *frame != 0) {
            throw InputError(scene.source + " is not animated: its one frame is 0, not " + std::to_string(*frame));
        }
        if (hasParticles(scene)) checkParticleFiles(scene, {*frame}); // names a missing file
        scene.keysOfFrame(*frame);                                    // throws for a missing frame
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
    // A particle sequence's frames are its files. A number missing between
    // two of them inside the range asked for is an error naming its file:
    // the first such number, found in one pass over the frames.
    if (hasParticles(scene) && scene.animated()) {
        if (range->first > all.front() && (selected.empty() || selected.front() > range->first))
            checkParticleFiles(scene, {range->first});
        for (std::size_t i = 1; i < selected.size(); ++i) {
            if (selected[i] != selected[i - 1] + 1) checkParticleFiles(scene, {selected[i - 1] + 1});
        }
        if (range->second < all.back() && (selected.empty() || selected.back() < range->second))
            checkParticleFiles(scene, {range->second});
    }
    if (selected.empty()) {
        throw InputError(scene.source + " has no frames in " + std::to_string(range->first) + "-"
                         + std::to_string(range->second));
    }
    return selected;
}

} // namespace softvdb
