#pragma once
/// @file WormRig.h
/// @brief The larva's rig (docs/model.md §7): the segment table, the step and
/// its timing, the tyre rings, and what `softvdb worm` reads from a rig file.

#include "softvdb/core/Defaults.h"
#include "softvdb/core/Error.h"
#include "softvdb/core/Math.h"
#include "softvdb/field/Kernel.h"

#include <string>
#include <vector>

namespace softvdb {

/// The rig: what `softvdb worm` reads. Defaults are the seed example.
struct WormRig
{
    std::string source = "(seed example)";
    std::vector<Vec3d> segments = seedSegments(); ///< (a, b, c) per segment, tail to head
    Vec3d direction{1.0, 0.0, 0.0};               ///< crawl direction, in the ground plane y = 0
    Vec3d start{0.0};                             ///< where the tail end rests at t = 0 (y ignored)
    double stepLength = 16.0;                     ///< P, world units
    double stepTime = 1.0;                        ///< seconds per step (T + PT)
    int steps = 1;
    double frameRate = 24.0; ///< frames per second
    /// Group sizes, tail to head; they sum to the segment count. The model
    /// depends on the tail alone (m_i = P·ℓ_i / Σ_tail ℓ); middle and head
    /// only name the rest, as the thesis does.
    int tailSegments = 8;
    int middleSegments = 3;
    int headSegments = 2;
    double contractionFraction = 0.3; ///< T / stepTime: phase 1's share of a step
    double spacing = 0.62;            ///< centre distance / (c_i + c_{i+1})
    double maxStepFraction = 0.25;    ///< MP / rest body length
    int ringKeys = 8;                 ///< sub-keys in each segment's tyre ring (0: none)
    double ringRadius = 0.5;          ///< ring centres' distance from the axis, in units of the main key's a
    double ringSize = 0.45;           ///< ring keys' a = b, in units of the main key's a
    double ringWeight = 0.35;
    double ringExponent = 2.5;    ///< the ring keys' superellipsoid n
    double magic = kDefaultMagic; ///< the Magic the ground contact is solved at
    KernelType kernel = KernelType::Quartic;
    /// The written scene's camera: one for the whole crawl (fixed), or one per
    /// frame that follows the body's centre from the side (track).
    enum class CameraMode { Fixed, Track };
    CameraMode camera = CameraMode::Fixed;
    double voxelSize = 0.5; ///< written into the scene
    Vec3d color{0.82, 0.62, 0.42};

    /// The seed's table (docs/model.md §7).
    static std::vector<Vec3d> seedSegments();
};

/// A rig that breaks an invariant; field() names the rig-file field at fault
/// ("step_length", "groups", …).
class RigError : public InputError
{
public:
    RigError(std::string field, const std::string& message)
        : InputError(message)
        , mField(std::move(field))
    {}
    const std::string& field() const { return mField; }

private:
    std::string mField;
};

/// Every invariant of a rig that no single field shows: group sizes against
/// the segment count, a step no longer than the maximum step, ranges of the
/// fractions. Throws RigError.
void checkRig(const WormRig& rig);

/// Rest length ℓ_i = 2·spacing·c_i summed over the segments.
double restBodyLengthOf(const WormRig& rig);

/// Reads a rig file (YAML; every field optional, see docs/larva.md). Throws
/// ParseError at the field at fault, also for what checkRig refuses.
WormRig readWormRig(const std::string& path);
WormRig parseWormRig(const std::string& text, const std::string& sourceName);

} // namespace softvdb
