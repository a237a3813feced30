// libFuzzer harness: the YAML/JSON scene reader. Every input must either
// read, and then survive a write and a read unchanged, or be refused with a
// softvdb::Error; anything else (a crash, another exception) is a finding.
#include "FuzzModel.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string text(reinterpret_cast<const char*>(data), size);
    softvdb::Scene scene;
    try {
        scene = softvdb::parseSceneYaml(text, "fuzz.yaml");
    } catch (const softvdb::Error&) {
        return 0; // refused, as it may be
    }
    softvdb::fuzz::expectRoundTrip(scene);
    return 0;
}
