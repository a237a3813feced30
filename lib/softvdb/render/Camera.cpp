#include "softvdb/render/Camera.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/Libm.h"

#include <algorithm>
#include <cmath>

namespace softvdb {

PinholeCamera::PinholeCamera(const Camera& camera)
    : mPosition(camera.position)
    , mTanHalfFov(libm::tan(camera.fovDegrees * M_PI / 360.0))
    , mWidth(camera.width)
    , mHeight(camera.height)
{
    const Vec3d forward = camera.lookAt - camera.position;
    if (!(forward.length() > 0.0)) throw InputError("camera: look_at must differ from position");
    mForward = forward.unit();
    const Vec3d right = mForward.cross(camera.up);
    if (!(right.length() > 1e-12)) throw InputError("camera: up must not be parallel to the view direction");
    mRight = right.unit();
    mUp = mRight.cross(mForward);
    if (mWidth < 1 || mHeight < 1) throw InputError("camera: resolution must be at least 1×1");
}

Ray PinholeCamera::ray(double px, double py) const
{
    const double aspect = double(mWidth) / double(mHeight);
    const double x = (px / mWidth * 2.0 - 1.0) * mTanHalfFov * aspect;
    const double y = (1.0 - py / mHeight * 2.0) * mTanHalfFov;
    return {mPosition, (mForward + mRight * x + mUp * y).unit()};
}

Mat4d PinholeCamera::worldToCamera() const
{
    // Rows of the rotation are the camera axes; in row-vector form they are
    // the columns. Translation last.
    Mat4d m = Mat4d::identity();
    for (int i = 0; i < 3; ++i) {
        m(i, 0) = mRight[i];
        m(i, 1) = mUp[i];
        m(i, 2) = mForward[i];
    }
    m(3, 0) = -mPosition.dot(mRight);
    m(3, 1) = -mPosition.dot(mUp);
    m(3, 2) = -mPosition.dot(mForward);
    return m;
}

Mat4d PinholeCamera::worldToNdc() const
{
    // Camera (x, y, z) ↦ (0.5 + 0.5 x / (z t a), 0.5 - 0.5 y / (z t), ·) with
    // t = tan(fov/2), a = W/H; w = z carries the divide.
    const double t = mTanHalfFov, a = double(mWidth) / double(mHeight);
    Mat4d projection = Mat4d::zero();
    projection(0, 0) = 0.5 / (t * a);
    projection(1, 1) = -0.5 / t;
    projection(2, 0) = 0.5;
    projection(2, 1) = 0.5;
    projection(2, 3) = 1.0;
    projection(3, 2) = 1.0; // z/w = 1/depth
    return worldToCamera() * projection;
}

Camera frameBounds(const BBoxd& bounds, int width, int height)
{
    Camera camera;
    camera.width = width;
    camera.height = height;
    camera.fovDegrees = 30.0;
    const Vec3d centre = bounds.getCenter();
    const Vec3d toCamera = Vec3d(0.55, 0.45, 0.7).unit();
    camera.up = Vec3d(0.0, 1.0, 0.0);
    // PinholeCamera's frame for this view.
    const Vec3d forward = -toCamera;
    const Vec3d right = forward.cross(camera.up).unit();
    const Vec3d up = right.cross(forward);
    const double tanY = libm::tan(camera.fovDegrees * M_PI / 360.0);
    const double tanX = tanY * double(width) / double(height);
    // The nearest distance from the centre at which every corner of the box
    // projects within 90% of the half-width and the half-height: a corner
    // at depth z beyond the centre and offsets x, y across the view needs
    // |x| ≤ 0.9·tanX·(d + z), and |y| likewise. The camera also stays
    // clear of the box's nearest corner.
    const double radius = std::max(0.5 * bounds.extents().length(), 1e-6);
    double distance = 1e-3 * radius;
    for (int c = 0; c < 8; ++c) {
        const Vec3d corner((c & 1 ? bounds.max() : bounds.min())[0], (c & 2 ? bounds.max() : bounds.min())[1],
                           (c & 4 ? bounds.max() : bounds.min())[2]);
        const Vec3d p = corner - centre;
        const double z = p.dot(forward);
        distance = std::max({distance, std::abs(p.dot(right)) / (0.9 * tanX) - z,
                             std::abs(p.dot(up)) / (0.9 * tanY) - z, 1.1 * -z + 1e-3 * radius});
    }
    camera.lookAt = centre;
    camera.position = centre + toCamera * distance;
    camera.specified = true;
    return camera;
}

} // namespace softvdb
