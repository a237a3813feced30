#pragma once
/// @file Shape.h
/// @brief The key shapes: one unit each in field/shapes/ (its traits and all
/// of its maths), the one dispatch over them, and the table that says what
/// each takes in scene files. docs/architecture.md lists what adding one
/// touches.

#include "softvdb/field/Kernel.h"
#include "softvdb/field/ShapeUnit.h"
#include "softvdb/field/shapes/Algebraic.h"
#include "softvdb/field/shapes/Cylinder.h"
#include "softvdb/field/shapes/Sphere.h"
#include "softvdb/field/shapes/Superellipsoid.h"

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace softvdb {

/// Calls f with a value of the unit of `shape`: the one dispatch over the
/// shapes, which every operation on a key's term goes through.
template <typename F> SOFTVDB_ALWAYS_INLINE decltype(auto) withShape(Shape shape, F&& f)
{
    switch (shape) {
    case Shape::Sphere: return f(SphereShape{});
    case Shape::Superellipsoid: return f(SuperellipsoidShape{});
    case Shape::Cylinder: return f(CylinderShape{});
    case Shape::Algebraic: return f(AlgebraicShape{});
    }
    return f(SuperellipsoidShape{});
}

inline constexpr std::size_t kShapeCount = 4;

/// What the scene reader, the writer and the tests need of each shape.
struct ShapeTraits
{
    Shape shape;
    std::string_view name;    ///< in scene files
    bool takesRadius;         ///< sized by `radius` (a = b = c); otherwise by `axes`
    bool takesN;              ///< has the gauge exponent `n`
    bool takesExponents;      ///< has `exponents` [n1, n2, n3]
    bool hasKernel;           ///< f = K(g²); otherwise f is the density 1 - Σ|t_i|^n_i
    KernelType defaultKernel; ///< when the scene names none (meaningful if hasKernel)
};

/// Every shape, in the order of the enum.
const std::array<ShapeTraits, kShapeCount>& shapeTable();

inline const ShapeTraits& shapeTraits(Shape shape) { return shapeTable()[std::size_t(shape)]; }

std::string_view shapeName(Shape shape);
std::optional<Shape> shapeFromName(std::string_view name);
/// The kernel a shape uses when the scene names none (docs/model.md §2).
KernelType defaultKernel(Shape shape);
/// "sphere, superellipsoid, cylinder or algebraic", for messages.
std::string shapeNameList();

} // namespace softvdb
