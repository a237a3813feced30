#pragma once
/// @file RenderPass.h
/// @brief The EXR passes a render can add beside RGBA, Z and N, by name.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace softvdb {

enum class RenderPass {
    Position,         ///< "P": world position (P.X P.Y P.Z, float)
    Albedo,           ///< "albedo": the blended key colour (ground colour on the ground)
    Diffuse,          ///< "diffuse": albedo × direct diffuse light, shadows included
    Specular,         ///< "specular": the highlight term
    Ambient,          ///< "ambient": albedo × ambient × AO; diffuse + specular + ambient = RGB
    Shadow,           ///< "shadow": per channel, the share of direct light the shadows take
    AmbientOcclusion, ///< "AO": the open fraction of the AO rays (1 without AO), grey
    Motion,           ///< "motion": screen-space forward motion, pixels per frame (motion.X, motion.Y)
    Field,            ///< "field": F at the hit (field.V, float)
    Cryptomatte,      ///< "cryptomatte": the CryptoKey layer of key ids
};

/// Every pass, in the order they are documented and written.
const std::vector<RenderPass>& allRenderPasses();

std::string_view renderPassName(RenderPass pass);

/// The pass of a name ("P", "albedo", …); nothing for any other.
std::optional<RenderPass> renderPassFromName(std::string_view name);

/// "P, albedo, …": the names, for messages.
std::string renderPassNames();

/// A comma-separated list (the command line's --passes): each name once;
/// "" is none. Throws InputError naming an unknown or repeated one.
std::vector<RenderPass> parseRenderPassList(std::string_view list);

} // namespace softvdb
