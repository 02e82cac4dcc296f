#pragma once
// Recoverable failure for user input (files, recipes, flags): a Result<T> holds
// either a value or an Error whose message already names where the problem is
// ("recipe.json:4:17: field 'tension': must be in [-1, 1], got 2").
//
//   Result<Recipe> r = parseRecipe(path);
//   if (!r) { std::cerr << r.error().message << "\n"; return 1; }
//   use(*r);
//
// Invariant violations are not Results: they use VKH_ASSERT (common/check.h).
#include <string>
#include <utility>
#include <variant>

namespace vkh {

struct Error {
    std::string message;
};

// Builds an Error from pieces streamed together: makeError("a", 3, "b").
template <class... Args> Error makeError(Args&&... args);

template <class T> class [[nodiscard]] Result {
  public:
    Result(T value) : m_v(std::move(value)) {}
    Result(Error e) : m_v(std::move(e)) {}
    explicit operator bool() const { return m_v.index() == 0; }
    bool ok() const { return m_v.index() == 0; }
    T& value() & { return std::get<0>(m_v); }
    const T& value() const& { return std::get<0>(m_v); }
    T&& value() && { return std::get<0>(std::move(m_v)); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    const Error& error() const { return std::get<1>(m_v); }

  private:
    std::variant<T, Error> m_v;
};

template <> class [[nodiscard]] Result<void> {
  public:
    Result() = default;
    Result(Error e) : m_err(std::move(e)), m_failed(true) {}
    explicit operator bool() const { return !m_failed; }
    bool ok() const { return !m_failed; }
    const Error& error() const { return m_err; }

  private:
    Error m_err;
    bool m_failed = false;
};

using Status = Result<void>;

std::string formatNumber(double v);
void appendPiece(std::string& out, const std::string& s);
void appendPiece(std::string& out, const char* s);
void appendPiece(std::string& out, char c);
void appendPiece(std::string& out, double v);
void appendPiece(std::string& out, float v);
template <class I>
requires std::is_integral_v<I>
void appendPiece(std::string& out, I v) {
    out += std::to_string(v);
}

template <class... Args> Error makeError(Args&&... args) {
    std::string s;
    (appendPiece(s, std::forward<Args>(args)), ...);
    return Error{std::move(s)};
}

} // namespace vkh

// Propagates a failed Result/Status out of the current function.
#define VKH_TRY(expr)                                                                              \
    do {                                                                                           \
        auto&& vkhTryResult_ = (expr);                                                             \
        if (!vkhTryResult_)                                                                        \
            return vkhTryResult_.error();                                                          \
    } while (0)
