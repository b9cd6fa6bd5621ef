// rectsample/vec.hpp - the library's small vectors, and adaptation of user vector types.
#pragma once

#include "value.hpp"

#include <type_traits>
#include <utility>
#if defined(__cpp_concepts) && __cpp_concepts >= 201907L && __has_include(<concepts>)
#include <concepts>
#endif

namespace rectsample {

template <class T>
struct vec2 {
    T x, y;
};

template <class T>
struct vec3 {
    using scalar = T;
    T x, y, z;

    friend vec3 operator+(const vec3& a, const vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
    friend vec3 operator-(const vec3& a, const vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
    friend vec3 operator-(const vec3& a) { return {-a.x, -a.y, -a.z}; }
    friend vec3 operator*(const vec3& a, const T& s) { return {a.x * s, a.y * s, a.z * s}; }
    friend vec3 operator*(const T& s, const vec3& a) { return {a.x * s, a.y * s, a.z * s}; }
    friend vec3 operator/(const vec3& a, const T& s) { return {a.x / s, a.y / s, a.z / s}; }
};

template <class T> T dot(const vec3<T>& a, const vec3<T>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T> vec3<T> cross(const vec3<T>& a, const vec3<T>& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T> T length_squared(const vec3<T>& a) { return dot(a, a); }
template <class T> T length(const vec3<T>& a) { return sqrt(dot(a, a)); }
template <class T> vec3<T> normalize(const vec3<T>& a) { return a / length(a); }
template <class T> vec3<T> select(const mask_t<T>& m, const vec3<T>& a, const vec3<T>& b) {
    return {select<T>(m, a.x, b.x), select<T>(m, a.y, b.y), select<T>(m, a.z, b.z)};
}
template <class T> vec2<T> select(const mask_t<T>& m, const vec2<T>& a, const vec2<T>& b) {
    return {select<T>(m, a.x, b.x), select<T>(m, a.y, b.y)};
}
template <class T> mask_t<T> all_finite(const vec3<T>& a) { return isfinite(a.x) && isfinite(a.y) && isfinite(a.z); }
/// Convert the scalar type (float <-> double <-> long double, lane types via value_traits).
template <class U, class T> vec3<U> vec_cast(const vec3<T>& a) {
    return {static_cast<U>(a.x), static_cast<U>(a.y), static_cast<U>(a.z)};
}
template <class T> vec3<T> broadcast(const vec3<scalar_t<T>>& a) { return {T(a.x), T(a.y), T(a.z)}; }
/// The vector in the setup precision wide_t<T> (double for float lanes), lane by lane.
template <class T> vec3<wide_t<T>> widen(const vec3<T>& a) {
    using VT = value_traits<T>;
    return {VT::widen(a.x), VT::widen(a.y), VT::widen(a.z)};
}

// ---------------------------------------------------------------------------
// Adapting user vector types. Specialise `vec3_adapter<V>` with
//   using scalar = ...;
//   static vec3<scalar> to(const V&);   static V from(const vec3<scalar>&);
// (integrations/glm/ does it for GLM). Types with public x, y, z members work as is.
template <class V, class Enable = void>
struct vec3_adapter;

template <class V>
struct vec3_adapter<V, std::void_t<decltype(std::declval<const V&>().x), decltype(std::declval<const V&>().y),
                                    decltype(std::declval<const V&>().z)>> {
    using scalar = std::decay_t<decltype(std::declval<const V&>().x)>;
    static vec3<scalar> to(const V& v) { return {v.x, v.y, v.z}; }
    static V from(const vec3<scalar>& v) {
        V r{};
        r.x = v.x;
        r.y = v.y;
        r.z = v.z;
        return r;
    }
};

#if defined(__cpp_concepts) && __cpp_concepts >= 201907L
/// A type rectsample can read and write as a 3-vector.
template <class V>
concept vec3_like = requires(const V& v, const vec3<typename vec3_adapter<V>::scalar>& w) {
    { vec3_adapter<V>::to(v) } -> std::same_as<vec3<typename vec3_adapter<V>::scalar>>;
    { vec3_adapter<V>::from(w) } -> std::same_as<V>;
};
#endif

/// User vector -> rectsample::vec3.
template <class V> auto to_vec3(const V& v) { return vec3_adapter<V>::to(v); }
/// rectsample::vec3 -> user vector type V.
template <class V, class T> V from_vec3(const vec3<T>& v) { return vec3_adapter<V>::from(v); }

}  // namespace rectsample
