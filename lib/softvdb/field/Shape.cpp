#include "softvdb/field/Shape.h"

namespace softvdb {

namespace {
template <typename... Units> constexpr std::array<ShapeTraits, sizeof...(Units)> traitsOf()
{
    return {{ShapeTraits{Units::kShape, Units::kName, Units::kSize == ShapeSize::Radius, Units::kTakesN,
                         Units::kTakesExponents, Units::kHasKernel, Units::kDefaultKernel}...}};
}
constexpr std::array<ShapeTraits, kShapeCount> kShapes =
    traitsOf<SphereShape, SuperellipsoidShape, CylinderShape, AlgebraicShape>();

constexpr bool inEnumOrder()
{
    for (std::size_t i = 0; i < kShapes.size(); ++i) {
        if (std::size_t(kShapes[i].shape) != i) return false;
    }
    return true;
}
static_assert(inEnumOrder(), "kShapes must list the shapes in the order of the enum");
} // namespace

const std::array<ShapeTraits, kShapeCount>& shapeTable() { return kShapes; }

std::string_view shapeName(Shape shape) { return shapeTraits(shape).name; }

std::optional<Shape> shapeFromName(std::string_view name)
{
    for (const ShapeTraits& traits : kShapes) {
        if (traits.name == name) return traits.shape;
    }
    return std::nullopt;
}

KernelType defaultKernel(Shape shape) { return shapeTraits(shape).defaultKernel; }

std::string shapeNameList()
{
    std::string list;
    for (std::size_t i = 0; i < kShapes.size(); ++i) {
        if (i > 0) list += i + 1 == kShapes.size() ? " or " : ", ";
        list += kShapes[i].name;
    }
    return list;
}

} // namespace softvdb
