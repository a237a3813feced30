#pragma once
/// @file FrameMotion.h
/// @brief How the keys of a frame move: each key is matched, by its id (by
/// its index where it has none), with the same key in the next listed frame,
/// or in the previous one for the last frame, and a point moves with its
/// key's frame: the point of gauge coordinates u = diag(1/a) Rᵀ (x − c) is
/// c′ + R′ diag(a′) u in the other frame. A point of the field moves with
/// the keys' motions blended by their shares |s_i w_i f_i| of the field.
///
/// Keys with their own velocity (particles) in a still scene move along it:
/// by v / rate a frame, rate the scene's frames a second.
///
/// Velocities are in world units per frame; multiply by the frame rate for
/// units per second.

#include "softvdb/field/FieldSampler.h"
#include "softvdb/scene/Scene.h"

#include <optional>
#include <vector>

namespace softvdb {

/// The keys at time `frame` (a frame number, fractional): between the
/// listed frames a and b around it, each key of a with its partner in b (by
/// id, by index where it has none) at u = (frame − a)/(b − a): centre, axes,
/// weight and colour linearly, orientation by quaternion slerp; the rest is
/// a's. Before the first and after the last listed frame, keys hold still.
/// A still scene's keys at any time. Throws InputError, naming both frames
/// and the key, for a key b lacks.
std::vector<Key> keysAt(const Scene& scene, double frame);

/// The keys at `offset` frames from frame `frame`: keysAt(frame + offset)
/// for an animation; for a still scene its keys, those with their own
/// velocity moved along it by v · offset / rate.
std::vector<Key> keysAt(const Scene& scene, int frame, double offset);

/// Whether some key has its own velocity (Key::velocity).
bool hasOwnVelocities(const std::vector<Key>& keys);

/// The camera at time `frame`, interpolated the same way between the two
/// listed frames' cameras (position, look-at, up and fov; the resolution
/// is a's).
Camera cameraAt(const Scene& scene, double frame);

class FrameMotion
{
public:
    /// The motion of frame `frame` of the scene. A still scene moves where
    /// its keys have their own velocities (to frame + 1); without them, or
    /// an animation of one frame, it does not move. Throws InputError, naming both
    /// frames and the id, for a key the neighbouring frame lacks.
    FrameMotion(const Scene& scene, int frame);

    bool moving() const { return mOther.has_value(); }
    /// The listed frame the motion is measured to: the next, or the previous
    /// for the last frame; this frame when not moving.
    int otherFrame() const { return mOtherFrame; }
    /// otherFrame() − this frame (negative: back); 1 when not moving.
    double frames() const { return mFrames; }

    /// The key's point at x (world), in world units per frame.
    Vec3d keyVelocity(std::size_t key, const Vec3d& world) const;

    /// The field's point at x: the keys' velocities blended by their shares
    /// of the field there (zero where no key reaches, or when not moving).
    Vec3d velocity(const FieldSampler& sampler, const Vec3d& world) const;

private:
    std::vector<Key> mKeys;                 // this frame's
    std::optional<std::vector<Key>> mOther; // the partners, in mKeys' order
    int mOtherFrame = 0;
    double mFrames = 1.0; // frames from this one to the other (negative: back)
};

} // namespace softvdb
