#include "softvdb/render/Cryptomatte.h"

#include <murmurhash.h>

#include <fmt/format.h>

#include <algorithm>
#include <cstring>

namespace softvdb {

std::uint32_t cryptomatteHash(std::string_view name)
{
    std::uint32_t out[1];
    lmmh_x86_32(name.data(), static_cast<unsigned int>(name.size()), 0, out);
    return out[0];
}

float cryptomatteId(std::string_view name)
{
    const std::uint32_t hash = cryptomatteHash(name);
    // The specification's conversion: keep sign and mantissa, clamp the
    // exponent so the float is neither zero, denormal, infinite nor NaN.
    const std::uint32_t exponent = std::clamp<std::uint32_t>((hash >> 23) & 0xffu, 1u, 254u);
    const std::uint32_t bits = (hash & 0x807fffffu) | (exponent << 23);
    float id;
    std::memcpy(&id, &bits, sizeof id);
    return id;
}

std::string cryptomatteHex(float id)
{
    std::uint32_t bits;
    std::memcpy(&bits, &id, sizeof bits);
    return fmt::format("{:08x}", bits);
}

CryptomatteLayer::CryptomatteLayer(std::string layer, std::vector<std::string> names, int width, int height)
    : mLayer(std::move(layer))
    , mNames(std::move(names))
{
    mIds.reserve(mNames.size());
    for (const std::string& name : mNames) mIds.push_back(cryptomatteId(name));
    const std::size_t pixels = std::size_t(width) * std::size_t(height);
    for (int r = 0; r < kCryptomatteRanks / 2; ++r) {
        ImageLayer ranks;
        ranks.name = fmt::format("{}{:02d}", mLayer, r);
        ranks.channels = {"R", "G", "B", "A"};
        ranks.fullFloat = true; // ids are bit patterns: half would destroy them
        ranks.data.assign(pixels * 4, 0.0f);
        mRanks.push_back(std::move(ranks));
    }
}

void CryptomatteLayer::setPixel(std::size_t pixel, std::vector<CryptomatteSample>& samples)
{
    std::sort(samples.begin(), samples.end(), [](const CryptomatteSample& a, const CryptomatteSample& b) {
        return a.coverage != b.coverage ? a.coverage > b.coverage : a.object < b.object;
    });
    const std::size_t kept = std::min<std::size_t>(samples.size(), kCryptomatteRanks);
    for (std::size_t rank = 0; rank < kept; ++rank) {
        float* out = &mRanks[rank / 2].data[4 * pixel + 2 * (rank % 2)];
        out[0] = mIds[samples[rank].object];
        out[1] = float(samples[rank].coverage);
    }
}

void CryptomatteLayer::addTo(Image& image)
{
    // The metadata key: the first 7 hex digits of the hash of the layer name.
    const std::string key = fmt::format("{:08x}", cryptomatteHash(mLayer)).substr(0, 7);
    std::string manifest = "{";
    for (std::size_t i = 0; i < mNames.size(); ++i) {
        std::string escaped;
        for (const char c : mNames[i]) {
            if (c == '"' || c == '\\') escaped += '\\';
            escaped += c;
        }
        manifest += fmt::format("{}\"{}\":\"{}\"", i ? "," : "", escaped, cryptomatteHex(mIds[i]));
    }
    manifest += "}";
    const std::string prefix = "cryptomatte/" + key + "/";
    image.attributes.emplace_back(prefix + "name", mLayer);
    image.attributes.emplace_back(prefix + "hash", "MurmurHash3_32");
    image.attributes.emplace_back(prefix + "conversion", "uint32_to_float32");
    image.attributes.emplace_back(prefix + "manifest", manifest);
    for (ImageLayer& ranks : mRanks) image.layers.push_back(std::move(ranks));
    mRanks.clear();
}

} // namespace softvdb
