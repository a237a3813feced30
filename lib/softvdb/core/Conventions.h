#pragma once
/// @file Conventions.h
/// @brief The conventions an export can follow for its client
/// (docs/clients.md): which world axis is up, and the time unit of
/// velocities. Scenes are y-up and velocities per second; a z-up client
/// (Blender) gets its +z where the scene has +y.

#include "softvdb/core/Math.h"

#include <optional>
#include <string_view>

namespace softvdb {

enum class UpAxis { Y, Z };
enum class VelocityUnit { Second, Frame };

struct ExportConventions
{
    UpAxis up = UpAxis::Y;
    VelocityUnit velocity = VelocityUnit::Second;
};

/// A world point or direction of the scene in the export's frame: for a
/// z-up export the rotation of +90° about x, (x, y, z) → (x, −z, y).
inline Vec3d toExportFrame(const Vec3d& v, UpAxis up) { return up == UpAxis::Z ? Vec3d(v[0], -v[2], v[1]) : v; }

/// The same rotation as a 4×4 matrix in OpenVDB's row-vector convention
/// (p′ = p · M).
inline Mat4d exportFrameMatrix(UpAxis up)
{
    Mat4d m = Mat4d::identity();
    if (up == UpAxis::Z) {
        m.setRow(1, openvdb::math::Vec4d(0.0, 0.0, 1.0, 0.0));  // +y → +z
        m.setRow(2, openvdb::math::Vec4d(0.0, -1.0, 0.0, 0.0)); // +z → −y
    }
    return m;
}

/// "y", "z" and "second", "frame", for the options; nothing for another name.
inline std::optional<UpAxis> upAxisFromName(std::string_view name)
{
    if (name == "y") return UpAxis::Y;
    if (name == "z") return UpAxis::Z;
    return std::nullopt;
}
inline std::optional<VelocityUnit> velocityUnitFromName(std::string_view name)
{
    if (name == "second") return VelocityUnit::Second;
    if (name == "frame") return VelocityUnit::Frame;
    return std::nullopt;
}

inline const char* upAxisName(UpAxis up) { return up == UpAxis::Z ? "z" : "y"; }
inline const char* velocityUnitName(VelocityUnit unit) { return unit == VelocityUnit::Frame ? "frame" : "second"; }

} // namespace softvdb
