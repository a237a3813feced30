#include "softvdb/io/ExrIO.h"

#include "softvdb/core/AtomicFile.h"
#include "softvdb/core/Error.h"
#include "softvdb/core/InputFile.h"
#include "softvdb/core/Version.h"

#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <ImfThreading.h>
#include <half.h>
#include <memory>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

namespace softvdb {

namespace {

Imath::M44f toM44f(const Mat4d& m)
{
    Imath::M44f out;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) out[i][j] = float(m(i, j));
    return out;
}

bool isDataLayer(const std::string& name)
{
    return name == "P" || name == "motion" || name == "cryptomatte" || name.rfind("CryptoKey", 0) == 0;
}

Imf::Compression toImf(ExrCompression c)
{
    switch (c) {
    case ExrCompression::None: return Imf::NO_COMPRESSION;
    case ExrCompression::Zip: return Imf::ZIP_COMPRESSION;
    case ExrCompression::Piz: return Imf::PIZ_COMPRESSION;
    case ExrCompression::Dwaa: return Imf::DWAA_COMPRESSION;
    }
    return Imf::ZIP_COMPRESSION;
}

/// OpenEXR's output on the AtomicFile's descriptor: the temporary is never
/// reopened by name. Buffered, because OpenEXR writes each block's header
/// fields separately; a seek (the offset table at the end) flushes first.
/// Errors are sticky: OutputFile's destructor writes the offset table and
/// swallows what it throws, so finish() reports them.
class DescriptorStream : public Imf::OStream
{
public:
    explicit DescriptorStream(AtomicFile& file)
        : Imf::OStream(file.path().c_str())
        , mFile(file)
    {
        mBuffer.reserve(kBuffer);
    }
    void write(const char c[], int n) override
    {
        if (mBuffer.size() + std::size_t(n) > kBuffer) flush();
        if (std::size_t(n) >= kBuffer) {
            guarded([&] { mFile.write(c, std::size_t(n)); });
        } else {
            mBuffer.insert(mBuffer.end(), c, c + n);
        }
        mPosition += std::uint64_t(n);
    }
    uint64_t tellp() override { return mPosition; }
    void seekp(uint64_t pos) override
    {
        flush();
        guarded([&] {
            if (::lseek(mFile.fd(), off_t(pos), SEEK_SET) < 0) {
                throw IoError("cannot write " + mFile.path() + ": " + std::strerror(errno));
            }
        });
        mPosition = pos;
    }
    /// Writes what is buffered; throws the first error of the stream's life.
    void finish()
    {
        flush();
        if (!mError.empty()) throw IoError(mError);
    }

private:
    void flush()
    {
        guarded([&] { mFile.write(mBuffer.data(), mBuffer.size()); });
        mBuffer.clear();
    }
    template <typename F> void guarded(F&& f)
    {
        if (!mError.empty()) throw IoError(mError);
        try {
            f();
        } catch (const IoError& e) {
            mError = e.what();
            throw;
        }
    }

    static constexpr std::size_t kBuffer = std::size_t(1) << 20;
    AtomicFile& mFile;
    std::vector<char> mBuffer;
    std::uint64_t mPosition = 0;
    std::string mError;
};

/// OpenEXR's input from a RegularFile: the check of an existing output
/// never reopens it by name.
class RegularFileStream : public Imf::IStream
{
public:
    RegularFileStream(const RegularFile& file, const std::string& path)
        : Imf::IStream(path.c_str())
        , mFile(file)
    {}
    bool read(char c[], int n) override
    {
        if (n < 0 || !mFile.readAt(c, std::size_t(n), mPosition)) throw Iex::InputExc("the file ends early");
        mPosition += std::uint64_t(n);
        return mPosition < mFile.size();
    }
    uint64_t tellg() override { return mPosition; }
    void seekg(uint64_t pos) override { mPosition = pos; }

private:
    const RegularFile& mFile;
    std::uint64_t mPosition = 0;
};

const char* const kRgba[] = {"R", "G", "B", "A"};
const char* const kNormal[] = {"N.X", "N.Y", "N.Z"};

} // namespace

void checkExrCompression(ExrCompression compression, const std::vector<std::string>& layerNames)
{
    if (compression != ExrCompression::Dwaa) return;
    for (const std::string& name : layerNames) {
        if (!isDataLayer(name)) continue;
        const std::string pass = name.rfind("CryptoKey", 0) == 0 ? "cryptomatte" : name;
        throw InputError("dwaa compression is lossy on every channel named R, G, B or Y and would corrupt the " + pass
                         + " pass; use zip or piz with it");
    }
}

std::optional<ExrCompression> exrCompressionFromName(std::string_view name)
{
    if (name == "zip") return ExrCompression::Zip;
    if (name == "piz") return ExrCompression::Piz;
    if (name == "dwaa") return ExrCompression::Dwaa;
    if (name == "none") return ExrCompression::None;
    return std::nullopt;
}

void writeExr(const std::string& path, const Image& image, const PinholeCamera& camera, const ExrSettings& settings)
{
    AtomicFile output(path);
    const std::size_t pixels = std::size_t(image.width) * image.height;
    // Left uninitialised (half's default constructor is trivial): every
    // element is written below, and zeroing 13 MB first costs a pass.
    const std::unique_ptr<half[]> rgba(new half[pixels * 4]), normal(new half[pixels * 3]);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pixels, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = 4 * r.begin(); i < 4 * r.end(); ++i) rgba[i] = half(image.rgba[i]);
        for (std::size_t i = 3 * r.begin(); i < 3 * r.end(); ++i) normal[i] = half(image.normal[i]);
    });
    std::vector<std::string> layerNames;
    for (const ImageLayer& layer : image.layers) layerNames.push_back(layer.name);
    checkExrCompression(settings.compression, layerNames);
    // The passes: half copies of the half layers, the float ones as they are.
    std::vector<std::unique_ptr<half[]>> layerHalves(image.layers.size());
    for (std::size_t l = 0; l < image.layers.size(); ++l) {
        const ImageLayer& layer = image.layers[l];
        if (layer.data.size() != pixels * layer.channels.size()) {
            throw IoError("cannot write " + path + ": pass " + layer.name + " has the wrong size");
        }
        if (layer.fullFloat) continue;
        layerHalves[l].reset(new half[layer.data.size()]);
        half* out = layerHalves[l].get();
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, layer.data.size(), 16384),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t i = r.begin(); i < r.end(); ++i) out[i] = half(layer.data[i]);
                          });
    }
    try {
        Imf::Header header(image.width, image.height);
        header.compression() = toImf(settings.compression);
        for (const char* c : kRgba) header.channels().insert(c, Imf::Channel(Imf::HALF));
        header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
        for (const char* c : kNormal) header.channels().insert(c, Imf::Channel(Imf::HALF));
        // p_scene = p_client · R⁻¹ (R orthonormal: its transpose). Not
        // multiplied by the identity, which would turn a −0 into +0.
        Mat4d worldToCamera = camera.worldToCamera(), worldToNdc = camera.worldToNdc();
        if (settings.up != UpAxis::Y) {
            const Mat4d fromClient = exportFrameMatrix(settings.up).transpose();
            worldToCamera = fromClient * worldToCamera;
            worldToNdc = fromClient * worldToNdc;
        }
        Imf::addWorldToCamera(header, toM44f(worldToCamera));
        Imf::addWorldToNDC(header, toM44f(worldToNdc));
        header.insert("software", Imf::StringAttribute(std::string("softvdb ") + kVersion));
        for (const ImageLayer& layer : image.layers) {
            for (const std::string& c : layer.channels) {
                header.channels().insert(layer.name + "." + c, Imf::Channel(layer.fullFloat ? Imf::FLOAT : Imf::HALF));
            }
        }
        for (const auto& [name, value] : image.attributes) header.insert(name, Imf::StringAttribute(value));

        Imf::FrameBuffer frame;
        const std::size_t xHalf = 4 * sizeof(half), yHalf = xHalf * image.width;
        for (int c = 0; c < 4; ++c) {
            frame.insert(kRgba[c], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(rgba.get() + c), xHalf, yHalf));
        }
        frame.insert("Z",
                     Imf::Slice(Imf::FLOAT, const_cast<char*>(reinterpret_cast<const char*>(image.depth.data())),
                                sizeof(float), sizeof(float) * image.width));
        const std::size_t xNormal = 3 * sizeof(half), yNormal = xNormal * image.width;
        for (int c = 0; c < 3; ++c) {
            frame.insert(kNormal[c],
                         Imf::Slice(Imf::HALF, reinterpret_cast<char*>(normal.get() + c), xNormal, yNormal));
        }
        for (std::size_t l = 0; l < image.layers.size(); ++l) {
            const ImageLayer& layer = image.layers[l];
            const std::size_t count = layer.channels.size();
            for (std::size_t c = 0; c < count; ++c) {
                const std::string name = layer.name + "." + layer.channels[c];
                if (layer.fullFloat) {
                    char* base = const_cast<char*>(reinterpret_cast<const char*>(layer.data.data() + c));
                    frame.insert(
                        name, Imf::Slice(Imf::FLOAT, base, count * sizeof(float), count * sizeof(float) * image.width));
                } else {
                    char* base = reinterpret_cast<char*>(layerHalves[l].get() + c);
                    frame.insert(name,
                                 Imf::Slice(Imf::HALF, base, count * sizeof(half), count * sizeof(half) * image.width));
                }
            }
        }
        // Compress line blocks on as many threads as the renderer may use;
        // the bytes do not depend on the count.
        const int threads = tbb::this_task_arena::max_concurrency();
        if (Imf::globalThreadCount() < threads) Imf::setGlobalThreadCount(threads);
        DescriptorStream stream(output);
        {
            Imf::OutputFile file(stream, header, threads);
            file.setFrameBuffer(frame);
            file.writePixels(image.height);
        } // the offset table is written as the file closes
        stream.finish();
    } catch (const IoError&) {
        throw;
    } catch (const std::exception& e) {
        throw IoError("cannot write " + path + ": " + e.what());
    }
    output.commit();
}

bool exrFileIsWhole(const std::string& path)
{
    const RegularFile file(path, RegularFile::Symlinks::Refuse);
    if (!file.isOpen()) return false;
    try {
        RegularFileStream stream(file, path);
        Imf::InputFile input(stream);
        if (!input.isComplete()) return false;
        // A block cut short past a whole offset table is found only by
        // reading it: decode one channel of every line.
        const Imath::Box2i window = input.header().dataWindow();
        const std::size_t width = std::size_t(window.max.x - window.min.x + 1);
        const std::size_t height = std::size_t(window.max.y - window.min.y + 1);
        const Imf::ChannelList& channels = input.header().channels();
        if (channels.begin() == channels.end()) return true;
        std::vector<float> values(width * height);
        Imf::FrameBuffer frame;
        char* base = reinterpret_cast<char*>(values.data())
            - (std::ptrdiff_t(window.min.y) * std::ptrdiff_t(width) + window.min.x) * std::ptrdiff_t(sizeof(float));
        frame.insert(channels.begin().name(), Imf::Slice(Imf::FLOAT, base, sizeof(float), sizeof(float) * width));
        input.setFrameBuffer(frame);
        input.readPixels(window.min.y, window.max.y);
        return true;
    } catch (const std::exception&) {
        return false;
    }
}

Image readExr(const std::string& path)
{
    try {
        Imf::InputFile file(path.c_str());
        const Imath::Box2i window = file.header().dataWindow();
        const int width = window.max.x - window.min.x + 1, height = window.max.y - window.min.y + 1;
        Image image(width, height);
        const std::size_t offset = std::size_t(window.min.y) * width + window.min.x;
        Imf::FrameBuffer frame;
        const auto slice = [&](std::vector<float>& data, int channels, int c, float fill) {
            char* base = reinterpret_cast<char*>(data.data() + c) - offset * channels * sizeof(float);
            return Imf::Slice(Imf::FLOAT, base, channels * sizeof(float), channels * sizeof(float) * width, 1, 1, fill);
        };
        for (int c = 0; c < 4; ++c) frame.insert(kRgba[c], slice(image.rgba, 4, c, 0.0f));
        frame.insert("Z", slice(image.depth, 1, 0, std::numeric_limits<float>::infinity()));
        for (int c = 0; c < 3; ++c) frame.insert(kNormal[c], slice(image.normal, 3, c, 0.0f));
        file.setFrameBuffer(frame);
        file.readPixels(window.min.y, window.max.y);
        return image;
    } catch (const std::exception& e) {
        throw IoError("cannot read " + path + ": " + e.what());
    }
}

} // namespace softvdb
