#include "softvdb/scene/RenderPass.h"

#include "softvdb/core/Error.h"

#include <algorithm>

namespace softvdb {

namespace {

struct Named
{
    RenderPass pass;
    std::string_view name;
};

constexpr Named kPasses[] = {
    {RenderPass::Position, "P"},          {RenderPass::Albedo, "albedo"},
    {RenderPass::Diffuse, "diffuse"},     {RenderPass::Specular, "specular"},
    {RenderPass::Ambient, "ambient"},     {RenderPass::Shadow, "shadow"},
    {RenderPass::AmbientOcclusion, "AO"}, {RenderPass::Motion, "motion"},
    {RenderPass::Field, "field"},         {RenderPass::Cryptomatte, "cryptomatte"},
};

} // namespace

const std::vector<RenderPass>& allRenderPasses()
{
    static const std::vector<RenderPass> passes = [] {
        std::vector<RenderPass> all;
        for (const Named& n : kPasses) all.push_back(n.pass);
        return all;
    }();
    return passes;
}

std::string_view renderPassName(RenderPass pass)
{
    for (const Named& n : kPasses) {
        if (n.pass == pass) return n.name;
    }
    return "?";
}

std::optional<RenderPass> renderPassFromName(std::string_view name)
{
    for (const Named& n : kPasses) {
        if (n.name == name) return n.pass;
    }
    return std::nullopt;
}

std::string renderPassNames()
{
    std::string names;
    for (const Named& n : kPasses) names += (names.empty() ? "" : ", ") + std::string(n.name);
    return names;
}

std::vector<RenderPass> parseRenderPassList(std::string_view list)
{
    std::vector<RenderPass> passes;
    if (list.empty()) return passes; // none: the beauty image alone
    std::size_t start = 0;
    while (start <= list.size()) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        const std::string_view name = list.substr(start, comma - start);
        const std::optional<RenderPass> pass = renderPassFromName(name);
        if (!pass) {
            throw InputError("--passes: unknown pass '" + std::string(name) + "' (expected " + renderPassNames() + ")");
        }
        if (std::find(passes.begin(), passes.end(), *pass) != passes.end()) {
            throw InputError("--passes: '" + std::string(name) + "' is given twice");
        }
        passes.push_back(*pass);
        start = comma + 1;
    }
    return passes;
}

} // namespace softvdb
