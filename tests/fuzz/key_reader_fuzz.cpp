// libFuzzer harness: the thesis's .key reader, and the scene it gives
// through the writer and the YAML reader.
#include "FuzzModel.h"

#include <softvdb/scene/KeyFileReader.h>

#include <cstddef>
#include <cstdint>
#include <sstream>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
    softvdb::Scene scene;
    try {
        scene = softvdb::parseKeyFile(in, "fuzz.key");
    } catch (const softvdb::Error&) {
        return 0;
    }
    softvdb::fuzz::expectRoundTrip(scene);
    return 0;
}
