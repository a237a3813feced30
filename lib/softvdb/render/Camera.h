#pragma once
/// @file Camera.h
/// @brief The pinhole camera of docs/model.md §6 and the matrices OpenEXR stores.
///
/// A sample at pixel (px, py) with offset (ox, oy) ∈ [0,1)² looks along the
/// ray through the image-plane point
///   right: ((px+ox)/W·2 - 1) · tan(fov/2) · W/H,   up: (1 - (py+oy)/H·2) · tan(fov/2)
/// at unit distance along the view axis. Pixel (0, 0) is the top-left.

#include "softvdb/core/Math.h"
#include "softvdb/core/Ray.h"
#include "softvdb/scene/Scene.h"

namespace softvdb {

class PinholeCamera
{
public:
    /// Throws InputError for a degenerate camera (up parallel to the view).
    explicit PinholeCamera(const Camera& camera);

    int width() const { return mWidth; }
    int height() const { return mHeight; }

    Ray ray(double px, double py) const; ///< px, py in pixels, fractional

    /// Distance along the view axis (OpenEXR's Z).
    double depth(const Vec3d& world) const { return (world - mPosition).dot(mForward); }

    /// World to OpenEXR camera space (left-handed: x right, y up, z forward),
    /// in OpenEXR's row-vector convention (p' = p · M).
    Mat4d worldToCamera() const;
    /// World to NDC ((0,0) top-left, (1,1) bottom-right of the image), row
    /// vectors with the homogeneous divide.
    Mat4d worldToNdc() const;

private:
    Vec3d mPosition, mForward, mRight, mUp;
    double mTanHalfFov;
    int mWidth, mHeight;
};

/// A camera that frames the box: looks at its centre from above and in front,
/// as near as keeps every corner of the box within 90% of the view's
/// half-width and half-height.
Camera frameBounds(const BBoxd& bounds, int width, int height);

} // namespace softvdb
