// PassCache: every pass's pipelines, each variant made when first asked for and kept for the
// renderer's lifetime (pipelines whose code depends on the scene or the settings: lavapipe
// compiles one on first use, 0.5-0.7 s for the path tracer). A new pass needs no member here:
// get<Pass>(variant) makes a cache for its type the first time.
#pragma once

#include <map>
#include <memory>
#include <typeindex>

#include "render/passes/pass.h"

namespace penumbra::render {

class PassCache {
public:
    explicit PassCache(PassContext context) : m_context(context) {}

    template <typename Pass> Result<const Pass*> get(const typename Pass::Variant& variant = {}) {
        auto& slot = m_caches[std::type_index(typeid(Pass))];
        if (!slot) slot = std::make_unique<Of<Pass>>();
        auto& passes = static_cast<Of<Pass>&>(*slot).passes;
        if (auto it = passes.find(variant); it != passes.end()) return &it->second;
        auto pass = Pass::create(m_context, variant);
        PENUMBRA_TRY(pass);
        return &passes.emplace(variant, std::move(*pass)).first->second;
    }

    // Whether get<Pass>(variant) has made this variant already (no pipeline is compiled here).
    template <typename Pass> bool has(const typename Pass::Variant& variant) const {
        auto it = m_caches.find(std::type_index(typeid(Pass)));
        return it != m_caches.end() && static_cast<const Of<Pass>&>(*it->second).passes.contains(variant);
    }

private:
    struct Base {
        virtual ~Base() = default;
    };
    template <typename Pass> struct Of : Base { std::map<typename Pass::Variant, Pass> passes; };
    PassContext m_context;
    std::map<std::type_index, std::unique_ptr<Base>> m_caches;
};

} // namespace penumbra::render
