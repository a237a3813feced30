// OpenVDB points: a PointDataGrid's P, pscale, v, Cd and id (ParticleIO.h),
// through OpenVDB's points API, whatever codec each attribute uses.
#include "softvdb/core/Error.h"
#include "softvdb/core/InputFile.h"
#include "softvdb/core/Text.h"
#include "softvdb/io/ParticleIO.h"

#include <openvdb/openvdb.h>
#include <openvdb/points/PointDataGrid.h>

#include <mutex>

namespace softvdb {

namespace {

/// An attribute of a leaf read as T where its value type is one of those
/// listed (float/half, vec3s, int32/int64), or nothing.
template <typename T>
std::unique_ptr<openvdb::points::AttributeHandle<T>> handleOf(const openvdb::points::PointDataTree::LeafNodeType& leaf,
                                                              const std::string& name)
{
    const std::size_t index = leaf.attributeSet().descriptor().find(name);
    if (index == openvdb::points::AttributeSet::INVALID_POS) return nullptr;
    const openvdb::points::AttributeArray& array = leaf.constAttributeArray(index);
    if (!array.hasValueType<T>()) return nullptr;
    return std::make_unique<openvdb::points::AttributeHandle<T>>(array);
}

} // namespace

Particles readVdbPoints(const std::string& path)
{
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
    const RegularFile check(path, RegularFile::Symlinks::Follow);
    if (!check.isOpen()) throw ParseError(path, 0, 0, "", "cannot open the particle file (" + check.reason() + ")");
    Particles out;
    out.source = path;
    try {
        openvdb::io::File file(path);
        file.open();
        openvdb::points::PointDataGrid::Ptr points;
        for (auto name = file.beginName(); name != file.endName(); ++name) {
            openvdb::GridBase::Ptr grid = file.readGrid(name.gridName());
            points = openvdb::gridPtrCast<openvdb::points::PointDataGrid>(grid);
            if (points) break;
        }
        file.close();
        if (!points) throw ParseError(path, 0, 0, "", "holds no point data grid (PointDataGrid) of particles");
        const openvdb::math::Transform& transform = points->transform();
        bool radii = false, velocities = false, colors = false, ids = false;
        for (auto leaf = points->tree().cbeginLeaf(); leaf; ++leaf) {
            auto position = handleOf<openvdb::Vec3f>(*leaf, "P");
            if (!position) throw ParseError(path, 0, 0, "", "a point leaf has no P attribute of vec3s");
            auto pscale = handleOf<float>(*leaf, "pscale");
            auto v = handleOf<openvdb::Vec3f>(*leaf, "v");
            auto cd = handleOf<openvdb::Vec3f>(*leaf, "Cd");
            auto id64 = handleOf<std::int64_t>(*leaf, "id");
            auto id32 = id64 ? nullptr : handleOf<std::int32_t>(*leaf, "id");
            if (out.positions.empty()) {
                radii = bool(pscale);
                velocities = bool(v);
                colors = bool(cd);
                ids = id64 || id32;
            }
            for (auto index = leaf->beginIndexOn(); index; ++index) {
                const openvdb::Vec3d voxel = index.getCoord().asVec3d() + openvdb::Vec3d(position->get(*index));
                out.positions.push_back(Vec3d(transform.indexToWorld(voxel)));
                if (radii) out.radii.push_back(pscale ? pscale->get(*index) : 0.0f);
                if (velocities) out.velocities.push_back(v ? v->get(*index) : Vec3f(0.0f));
                if (colors) out.colors.push_back(cd ? cd->get(*index) : Vec3f(0.8f));
                if (ids) out.ids.push_back(id64 ? id64->get(*index) : id32 ? id32->get(*index) : 0);
            }
        }
    } catch (const openvdb::Exception& e) {
        throw ParseError(path, 0, 0, "", "cannot read its points (truncated or corrupt?): " + briefMessage(e.what()));
    }
    for (std::size_t i = 0; i < out.positions.size(); ++i) {
        if (!isFinite(out.positions[i]))
            throw ParseError(path, 0, 0, "", "particle " + std::to_string(i) + ": position is not finite");
        if (!out.radii.empty() && !(out.radii[i] > 0.0f && std::isfinite(out.radii[i]))) {
            throw ParseError(path, 0, 0, "", "particle " + std::to_string(i) + ": pscale must be finite and > 0");
        }
    }
    return out;
}

} // namespace softvdb
