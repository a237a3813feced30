// libFuzzer harness: the larva's rig reader and its model. A rig that reads
// must give a model whose poses are finite and whose keys validate; the keys
// of one pose (ground contact included) are computed for rigs small enough
// to keep the fuzzer fast.
#include "FuzzModel.h"

#include <softvdb/anim/WormModel.h>
#include <softvdb/anim/WormRig.h>

#include <cmath>
#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string text(reinterpret_cast<const char*>(data), size);
    softvdb::WormRig rig;
    try {
        rig = softvdb::parseWormRig(text, "fuzz.rig.yaml");
    } catch (const softvdb::Error&) {
        return 0;
    }
    try {
        const softvdb::WormModel model(rig);
        const double end = rig.steps * rig.stepTime;
        for (double t : {0.0, 0.37 * end, end}) {
            const softvdb::WormPose pose = model.poseAt(t);
            for (const softvdb::SegmentPose& s : pose.segments) {
                if (!(s.length > 0.0) || !std::isfinite(s.start) || !softvdb::isFinite(s.axes)) {
                    softvdb::fuzz::finding("a pose with a non-finite or empty segment");
                }
            }
        }
        if (rig.segments.size() * std::size_t(1 + rig.ringKeys) <= 200) {
            for (const softvdb::Key& key : model.keysOf(model.poseAt(0.5 * end))) key.validate();
        }
    } catch (const softvdb::Error&) {
        // Refused with a message: allowed.
    }
    return 0;
}
