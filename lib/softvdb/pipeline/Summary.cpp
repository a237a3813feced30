#include "softvdb/pipeline/Summary.h"

#include "softvdb/grid/Lattice.h"

namespace softvdb {

SceneSummary summarizeFrame(const Scene& scene, int frame)
{
    const std::vector<Key>& keys = scene.keysOfFrame(frame);
    checkIndexRange(keys, scene.voxelSize, scene.source);
    SceneSummary summary;
    summary.keyCount = keys.size();
    for (const Key& key : keys) {
        if (summary.keys.size() < kSummaryKeyRows) {
            summary.keys.push_back(
                {summary.keys.size(), key.id, key.shape, key.sign, key.axes, key.loneSurface(scene.magic)});
        }
        ++summary.shapeCounts[std::size_t(key.shape)];
        if (key.sign < 0) ++summary.negativeKeys;
        if (&key == &keys.front())
            summary.bounds = key.worldBounds();
        else
            summary.bounds.expand(key.worldBounds());
    }
    summary.estimate = estimateRaster(keys, scene.voxelSize);
    summary.band = estimateBand(keys, scene.magic, scene.voxelSize);
    return summary;
}

} // namespace softvdb
