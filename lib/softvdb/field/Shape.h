#pragma once
/// @file Shape.h
/// @brief The key shapes and the one table that says what each takes: its
/// scene-file name, how its size is given, which exponents and whether a
/// kernel. Adding a shape means a row here, a case in Falloff.h, and the
/// compiler's -Wswitch list of every other site.

#include "softvdb/field/Kernel.h"

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace softvdb {

enum class Shape { Sphere, Superellipsoid, Cylinder, Algebraic };

inline constexpr std::size_t kShapeCount = 4;

struct ShapeTraits
{
    Shape shape;
    std::string_view name;      ///< in scene files
    bool takesRadius;           ///< sized by `radius` (a = b = c); otherwise by `axes`
    bool takesN;                ///< has the gauge exponent `n`
    bool takesExponents;        ///< has `exponents` [n1, n2, n3]
    bool hasKernel;             ///< f = K(g²); otherwise f is the density 1 - Σ|t_i|^n_i
    KernelType defaultKernel;   ///< when the scene names none (meaningful if hasKernel)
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
