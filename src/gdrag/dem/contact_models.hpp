#pragma once
// The contact models the engine can run, chosen by name ([simulation] contact_model). A model
// is one type that owns its law, its stored energy and its history:
//   static constexpr const char* kName;                 its name in configs
//   explicit Model(const ContactModelSettings&);        fails on parameters it cannot use
//   template <RollingModel R, class V>
//   BasicContactForce<V> force(const PairConstants&, const BasicContactGeometry<V>&, double dt,
//                              BasicContactHistory<V>&, bool advance_springs) const;
//   double elastic_energy(const PairConstants&, double R*, double m*, double δ,
//                         const ContactHistory&) const;
//   static ContactHistory reversed(const ContactHistory&);  // the history seen from the other side
// Its history is a BasicContactHistory (a tangential spring, and a rolling spring with EPSD
// rolling); the engine carries it across neighbor-list builds and flips it with reversed().
// A new model is a new header and one entry in ContactModels.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

#include "gdrag/core/error.hpp"
#include "gdrag/dem/hertz_mindlin.hpp"
#include "gdrag/dem/hooke.hpp"

namespace gdrag::dem {

using ContactModels = std::tuple<HertzMindlin, Hooke>;
inline constexpr std::uint32_t kContactModelCount = std::tuple_size_v<ContactModels>;

namespace detail {
template <std::size_t... I>
constexpr std::array<const char*, sizeof...(I)> contact_model_names(std::index_sequence<I...>) {
  return {std::tuple_element_t<I, ContactModels>::kName...};
}
template <class F, std::size_t... I>
decltype(auto) with_contact_model(const ContactModelSettings& s, F&& f, std::index_sequence<I...>) {
  using Result = decltype(f(std::declval<const std::tuple_element_t<0, ContactModels>&>()));
  if constexpr (std::is_void_v<Result>) {
    // The fold's value is only its short-circuit: the cast says so (clang warns otherwise).
    (void)((s.index == I ? (f(std::tuple_element_t<I, ContactModels>(s)), true) : false) || ...);
  } else {
    std::optional<Result> out;
    (void)((s.index == I ? (out.emplace(f(std::tuple_element_t<I, ContactModels>(s))), true)
                         : false) ||
           ...);
    return std::move(*out);
  }
}
}  // namespace detail

inline constexpr auto kContactModelNames =
    detail::contact_model_names(std::make_index_sequence<kContactModelCount>());

// The index of the model called `name`, if there is one.
inline std::optional<std::uint32_t> contact_model_index(std::string_view name) {
  for (std::uint32_t k = 0; k < kContactModelCount; ++k)
    if (name == kContactModelNames[k]) return k;
  return std::nullopt;
}
inline const char* contact_model_name(std::uint32_t index) {
  return index < kContactModelCount ? kContactModelNames[index] : "unknown";
}

// f(model) with the model `s` chooses, made from `s`. The index must be valid.
template <class F>
decltype(auto) with_contact_model(const ContactModelSettings& s, F&& f) {
  if (s.index >= kContactModelCount) fail("no contact model number {}", s.index);
  return detail::with_contact_model(s, std::forward<F>(f),
                                    std::make_index_sequence<kContactModelCount>());
}

// f(model, rolling), the rolling model as a std::integral_constant: both as compile-time types,
// for the force loops.
template <class F>
void with_contact_law(const ContactModelSettings& s, RollingModel rolling, F&& f) {
  with_contact_model(s, [&](const auto& model) {
    switch (rolling) {
      case RollingModel::none:
        return f(model, std::integral_constant<RollingModel, RollingModel::none>{});
      case RollingModel::cdt:
        return f(model, std::integral_constant<RollingModel, RollingModel::cdt>{});
      case RollingModel::epsd:
        return f(model, std::integral_constant<RollingModel, RollingModel::epsd>{});
    }
  });
}

}  // namespace gdrag::dem
