// Errors as values. Expected failures (bad files, bad flags, no suitable device, a render
// that could not finish) come back as Result<T>; the CLI turns one into a single line.
// No exceptions cross Penumbra's public API.
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace penumbra {

// Who can fix it, and the CLI's exit code.
enum class ErrorKind {
    BadInput,      // a file or an argument is wrong: the caller can fix it (CLI exit code 2)
    Unsupported,   // no device or driver can do what was asked (exit code 1)
    RenderFailure, // Vulkan or I/O failed while working (exit code 1)
    Cancelled,     // the caller's progress callback asked to stop (penumbra/renderer.h; exit code 130)
};

// One expected failure: its kind and one line saying what went wrong where.
struct Error {
    ErrorKind kind = ErrorKind::RenderFailure;
    std::string message; // one line: "<what/where>: <what was wrong>[; <what was expected>]"
};

inline Error badInput(std::string message) {
    return {ErrorKind::BadInput, std::move(message)};
}
inline Error unsupported(std::string message) {
    return {ErrorKind::Unsupported, std::move(message)};
}
inline Error renderFailure(std::string message) {
    return {ErrorKind::RenderFailure, std::move(message)};
}
inline Error cancelled(std::string message) {
    return {ErrorKind::Cancelled, std::move(message)};
}

// A value or an Error (std::expected is C++23; this is the subset Penumbra needs).
template <typename T> class [[nodiscard]] Result {
public:
    Result(T value) : m_v(std::in_place_index<0>, std::move(value)) {}
    Result(Error error) : m_v(std::in_place_index<1>, std::move(error)) {}

    bool ok() const { return m_v.index() == 0; }
    explicit operator bool() const { return ok(); }

    T& value() & { return std::get<0>(m_v); }
    const T& value() const& { return std::get<0>(m_v); }
    T&& value() && { return std::get<0>(std::move(m_v)); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }

    const Error& error() const { return std::get<1>(m_v); }

private:
    std::variant<T, Error> m_v;
};

// Result<void>: success or an Error.
template <> class [[nodiscard]] Result<void> {
public:
    Result() = default;
    Result(Error error) : m_error(std::move(error)), m_failed(true) {}
    bool ok() const { return !m_failed; }
    explicit operator bool() const { return ok(); }
    const Error& error() const { return m_error; }

private:
    Error m_error;
    bool m_failed = false;
};

} // namespace penumbra

// Propagates an error from an expression returning Result<...>; evaluates to nothing.
#define PENUMBRA_TRY(expr)                                                                                             \
    do {                                                                                                               \
        if (auto&& penumbraTryResult_ = (expr); !penumbraTryResult_.ok()) return penumbraTryResult_.error();           \
    } while (0)

// Assigns the value of an expression returning Result<T> to `target`, or propagates its error.
#define PENUMBRA_ASSIGN(target, expr)                                                                                  \
    do {                                                                                                               \
        auto&& penumbraAssignResult_ = (expr);                                                                         \
        if (!penumbraAssignResult_.ok()) return penumbraAssignResult_.error();                                         \
        (target) = std::move(*penumbraAssignResult_);                                                                  \
    } while (0)
