// Accessor validation and reads (glTF 2.0 sections 3.6 and 3.11). Every check happens
// before anything is read or allocated: a file may declare any count, offset or stride,
// so sizes are computed in 64 bits with overflow checks against the real buffer sizes.
#include <algorithm>
#include <cstring>

#include "scene/gltf_internal.h"

namespace penumbra::gltf {

namespace {

std::string typeName(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT2: return "MAT2";
    case TINYGLTF_TYPE_MAT3: return "MAT3";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    default: return "type " + std::to_string(type);
    }
}

std::string componentName(int ct) {
    switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
    default: return "component type " + std::to_string(ct);
    }
}

size_t componentSize(int ct) {
    switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
    }
}

bool contains(const std::vector<int>& v, int x) {
    return std::find(v.begin(), v.end(), x) != v.end();
}

Result<void> checkKind(const Context& ctx, const std::string& where, const tinygltf::Accessor& a,
                       const AccessorRule& rule) {
    if (!contains(rule.types, a.type))
        return ctx.fail(where + ": type " + typeName(a.type) + " is not allowed for " + rule.what);
    const bool plain = contains(rule.floatOk, a.componentType) && !a.normalized;
    const bool norm = contains(rule.normOnly, a.componentType) && a.normalized;
    if (!plain && !norm)
        return ctx.fail(where + ": " + std::string(a.normalized ? "normalized " : "") + componentName(a.componentType) +
                        " is not allowed for " + rule.what);
    return {};
}

// The bytes [offset, offset + bytes) of a buffer view, or an error naming `what`.
Result<const uint8_t*> viewRange(const Context& ctx, const std::string& what, int view, int offset, uint64_t bytes) {
    auto bv = checkedBufferView(ctx, view);
    if (!bv) return bv.error();
    const tinygltf::BufferView& b = *bv.value();
    if (offset < 0 || uint64_t(offset) > b.byteLength || bytes > b.byteLength - uint64_t(offset))
        return ctx.fail(what + ": offset " + std::to_string(offset) + " + " + std::to_string(bytes) +
                        " bytes exceeds buffer view " + std::to_string(view) + " (" + std::to_string(b.byteLength) +
                        " bytes)");
    return ctx.model.buffers[size_t(b.buffer)].data.data() + b.byteOffset + offset;
}

// glTF 3.6.2.3: the dense elements (base view or zeros) with `sparse.count` of them
// replaced; the indices must increase strictly and stay below the accessor's count.
Result<void> applySparse(const Context& ctx, const std::string& where, const tinygltf::Accessor& a, AccessorView& v) {
    const auto& sp = a.sparse;
    const size_t elementSize = componentSize(a.componentType) * size_t(v.components);
    if (sp.count < 1 || size_t(sp.count) > v.count)
        return ctx.fail(where + ": sparse count " + std::to_string(sp.count) + " is not in 1.." +
                        std::to_string(v.count));
    const size_t indexSize = sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 1
                             : sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                             : sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT   ? 4
                                                                                                  : 0;
    if (indexSize == 0)
        return ctx.fail(where + ": sparse indices are " + componentName(sp.indices.componentType) +
                        ", not UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    auto indices = viewRange(ctx, where + " sparse indices", sp.indices.bufferView, sp.indices.byteOffset,
                             uint64_t(sp.count) * indexSize);
    PENUMBRA_TRY(indices);
    auto values = viewRange(ctx, where + " sparse values", sp.values.bufferView, sp.values.byteOffset,
                            uint64_t(sp.count) * elementSize);
    PENUMBRA_TRY(values);
    auto dense = std::make_shared<std::vector<uint8_t>>(v.count * elementSize, uint8_t(0));
    if (v.data)
        for (size_t i = 0; i < v.count; ++i)
            std::memcpy(dense->data() + i * elementSize, v.data + i * v.stride, elementSize);
    const AccessorView indexView{*indices, nullptr, size_t(sp.count), indexSize, sp.indices.componentType, 1, false};
    for (size_t j = 0; j < size_t(sp.count); ++j) {
        const uint32_t i = readIndex(indexView, j);
        if (i >= v.count)
            return ctx.fail(where + ": sparse index " + std::to_string(i) + " is not below the count " +
                            std::to_string(v.count));
        if (j > 0 && i <= readIndex(indexView, j - 1))
            return ctx.fail(where + ": sparse indices do not increase strictly (" +
                            std::to_string(readIndex(indexView, j - 1)) + " then " + std::to_string(i) + ")");
        std::memcpy(dense->data() + size_t(i) * elementSize, *values + j * elementSize, elementSize);
    }
    v.data = dense->data();
    v.stride = elementSize;
    v.owned = std::move(dense);
    return {};
}

} // namespace

Result<const tinygltf::BufferView*> checkedBufferView(const Context& ctx, int index) {
    const auto& m = ctx.model;
    if (index < 0 || size_t(index) >= m.bufferViews.size())
        return ctx.fail("buffer view " + std::to_string(index) + " does not exist");
    const tinygltf::BufferView& bv = m.bufferViews[size_t(index)];
    const std::string name = "buffer view " + std::to_string(index);
    if (bv.buffer < 0 || size_t(bv.buffer) >= m.buffers.size())
        return ctx.fail(name + ": buffer " + std::to_string(bv.buffer) + " does not exist");
    const uint64_t bufferSize = m.buffers[size_t(bv.buffer)].data.size();
    if (uint64_t(bv.byteOffset) > bufferSize || uint64_t(bv.byteLength) > bufferSize - bv.byteOffset)
        return ctx.fail(name + ": offset " + std::to_string(bv.byteOffset) + " + length " +
                        std::to_string(bv.byteLength) + " exceeds buffer " + std::to_string(bv.buffer) + " (" +
                        std::to_string(bufferSize) + " bytes)");
    return &bv;
}

Result<AccessorView> viewAccessor(const Context& ctx, int index, const AccessorRule& rule) {
    const auto& m = ctx.model;
    if (index < 0 || size_t(index) >= m.accessors.size())
        return ctx.fail(std::string(rule.what) + ": accessor " + std::to_string(index) + " does not exist (" +
                        std::to_string(m.accessors.size()) + " accessors)");
    const tinygltf::Accessor& a = m.accessors[size_t(index)];
    const std::string where = "accessor " + std::to_string(index) + " (" + rule.what + ")";
    PENUMBRA_TRY(checkKind(ctx, where, a, rule));
    AccessorView v;
    v.count = a.count;
    v.componentType = a.componentType;
    v.components = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    v.normalized = a.normalized;
    const uint64_t elementSize = componentSize(a.componentType) * uint64_t(v.components);
    if (a.count == 0) return ctx.fail(where + ": count is 0");
    // No buffer view: all zeros (glTF 3.6.2.3), data stays null. Bound the count: it
    // becomes an allocation (a sparse accessor's dense copy, or the caller's arrays).
    if (a.bufferView < 0) {
        if (a.count > ctx.limits.zeroElements)
            return ctx.fail(where + ": count " + std::to_string(a.count) + " without a buffer view," +
                            overLimit("zero-elements", ctx.limits.zeroElements));
        if (a.sparse.isSparse) PENUMBRA_TRY(applySparse(ctx, where, a, v));
        return v;
    }
    auto view = checkedBufferView(ctx, a.bufferView);
    if (!view) return view.error();
    const tinygltf::BufferView& bv = *view.value();
    const std::string bvName = "buffer view " + std::to_string(a.bufferView);
    const uint64_t stride = bv.byteStride ? uint64_t(bv.byteStride) : elementSize;
    if (stride < elementSize)
        return ctx.fail(where + ": byteStride " + std::to_string(stride) + " of " + bvName +
                        " is smaller than the element (" + std::to_string(elementSize) + " bytes)");
    // byteOffset + stride * (count - 1) + elementSize <= byteLength, without overflow.
    uint64_t span = 0;
    if (uint64_t(a.byteOffset) > bv.byteLength || __builtin_mul_overflow(stride, uint64_t(a.count - 1), &span) ||
        __builtin_add_overflow(span, elementSize + uint64_t(a.byteOffset), &span) || span > bv.byteLength)
        return ctx.fail(where + ": offset " + std::to_string(a.byteOffset) + " + count " + std::to_string(a.count) +
                        " x stride " + std::to_string(stride) + " exceeds " + bvName + " (" +
                        std::to_string(bv.byteLength) + " bytes)");
    v.data = m.buffers[size_t(bv.buffer)].data.data() + bv.byteOffset + a.byteOffset;
    v.stride = size_t(stride);
    if (a.sparse.isSparse) PENUMBRA_TRY(applySparse(ctx, where, a, v));
    return v;
}

namespace {

// One component as a float; normalized integers per glTF 3.11: unsigned c / max,
// signed max(c / max, -1).
float component(const AccessorView& v, const uint8_t* p) {
    switch (v.componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float f;
        std::memcpy(&f, p, 4);
        return f;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return v.normalized ? float(*p) / 255.0f : float(*p);
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
        const float c = float(int8_t(*p));
        return v.normalized ? std::max(c / 127.0f, -1.0f) : c;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t s;
        std::memcpy(&s, p, 2);
        return v.normalized ? float(s) / 65535.0f : float(s);
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t s;
        std::memcpy(&s, p, 2);
        return v.normalized ? std::max(float(s) / 32767.0f, -1.0f) : float(s);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        uint32_t u;
        std::memcpy(&u, p, 4);
        return float(u);
    }
    default: return 0.0f;
    }
}

} // namespace

glm::vec4 readFloat4(const AccessorView& v, size_t i) {
    glm::vec4 out(0.0f);
    if (!v.data) return out;
    const uint8_t* p = v.data + i * v.stride;
    const size_t cs = componentSize(v.componentType);
    for (int c = 0; c < std::min(v.components, 4); ++c)
        out[c] = component(v, p + size_t(c) * cs);
    return out;
}

uint32_t readIndex(const AccessorView& v, size_t i) {
    if (!v.data) return 0;
    const uint8_t* p = v.data + i * v.stride;
    switch (v.componentType) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t s;
        std::memcpy(&s, p, 2);
        return s;
    }
    default: {
        uint32_t u;
        std::memcpy(&u, p, 4);
        return u;
    }
    }
}

} // namespace penumbra::gltf
