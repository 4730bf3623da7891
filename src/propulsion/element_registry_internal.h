// lvstab propulsion — internal: the registry of feed-element kinds and the generic dispatchers
// through which FeedSystem, Network, the added mass, the state space and the readers reach a
// kind (docs/propulsion.md, "The element registry").
//
// The storage stays the public std::variant Element (feed_system.h): its alternatives ARE the
// registry. Each alternative T has its ElementKind<T> (element_kind_internal.h), included
// below; the static_assert checks that each is complete (ElementKindFor). A dispatcher maps a
// variant index (the prepared `kind` of the sweeps) or an Element to its ElementKind at compile
// time: no virtual call, no per-kind code outside the kind's own file.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "element_accumulator_internal.h"
#include "element_compliance_internal.h"
#include "element_distributed_line_internal.h"
#include "element_junction_internal.h"
#include "element_kind_internal.h"
#include "element_line_internal.h"
#include "element_measured_internal.h"
#include "element_pump_internal.h"
#include "lvstab/io/model_keys.h"

namespace lvstab::propulsion::detail {

/// What an ElementKind<T> must provide (the defaults of KindDefaults included).
template <class T, class K = ElementKind<T>>
concept ElementKindFor = requires(T& element, const T& const_element, const PrepareContext& context,
                                  const std::string& w, std::vector<TimeScale>& scales,
                                  Downstream& down, Upstream& up, const SweepElement& sweep,
                                  Complex s) {
  { K::kName } -> std::convertible_to<std::string_view>;
  { K::kKeys } -> std::convertible_to<std::string_view>;
  { K::kTranscendental } -> std::convertible_to<bool>;
  { K::kTabulated } -> std::convertible_to<bool>;
  { K::kIsPump } -> std::convertible_to<bool>;
  { K::prepare(element, context, w) } -> std::same_as<Coefficients>;
  { K::inletArea(const_element) } -> std::same_as<double>;
  { K::inertialMass(const_element, 1.0) } -> std::same_as<double>;
  { K::branches(const_element) } -> std::same_as<int>;
  K::timeScales(const_element, w, scales);
  K::backward(down, down, sweep, s);
  K::forward(up, up, sweep, s);
  { K::transfer(sweep, s) } -> std::same_as<Matrix2cd>;
};

template <class... T>
constexpr bool everyKindComplete(std::type_identity<std::variant<T...>> /*registry*/) {
  return (ElementKindFor<T> && ...);
}
static_assert(
    everyKindComplete(std::type_identity<Element>{}),
    "every alternative of Element needs a complete ElementKind (element_kind_internal.h)");

inline constexpr std::size_t kElementKinds = std::variant_size_v<Element>;

template <class... T>
constexpr std::array<std::string_view, sizeof...(T)> kindNames(
    std::type_identity<std::variant<T...>> /*registry*/) {
  return {ElementKind<T>::kName...};
}
template <class... T>
constexpr std::array<std::string_view, sizeof...(T)> kindKeys(
    std::type_identity<std::variant<T...>> /*registry*/) {
  return {ElementKind<T>::kKeys...};
}
template <class... T>
constexpr std::array<bool, sizeof...(T)> kindTabulated(
    std::type_identity<std::variant<T...>> /*registry*/) {
  return {ElementKind<T>::kTabulated...};
}

/// The `type` of each kind in variant order ("line", "distributed_line", ...).
inline constexpr std::array<std::string_view, kElementKinds> kElementKindNames =
    kindNames(std::type_identity<Element>{});
/// The model-file key table (io/model_keys.h) of each kind ("propulsion.line", ...).
inline constexpr std::array<std::string_view, kElementKinds> kElementKindKeys =
    kindKeys(std::type_identity<Element>{});
inline constexpr std::array<bool, kElementKinds> kElementKindTabulated =
    kindTabulated(std::type_identity<Element>{});

constexpr bool namesDistinct() {
  for (std::size_t i = 0; i < kElementKinds; ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (kElementKindNames[i] == kElementKindNames[j]) return false;
    }
  }
  return true;
}
static_assert(namesDistinct(), "two element kinds share a `type` name");

/// The ElementKind of a std::type_identity<T> (the argument withKind passes).
template <class Id>
using KindOf = ElementKind<typename Id::type>;

/// f(std::type_identity<T>{}) for the alternative T whose variant index is `kind` (the
/// prepared kind of the sweeps; always a valid index).
template <std::size_t I = 0, class F>
inline decltype(auto) withKind(int kind, F&& f) {
  using T = std::variant_alternative_t<I, Element>;
  if constexpr (I + 1 == kElementKinds) {
    return f(std::type_identity<T>{});
  } else {
    if (kind == static_cast<int>(I)) return f(std::type_identity<T>{});
    return withKind<I + 1>(kind, std::forward<F>(f));
  }
}

/// f(ElementKind<T>{}, element) for the alternative T that `element` holds.
template <class E, class F>
requires std::same_as<std::remove_const_t<E>, Element>
inline decltype(auto) visitKind(E& element, F&& f) {
  return std::visit(
      [&](auto& alternative) -> decltype(auto) {
        return f(ElementKind<std::remove_cvref_t<decltype(alternative)>>{}, alternative);
      },
      element);
}

inline std::string_view elementKindName(int kind) {
  return kElementKindNames.at(static_cast<std::size_t>(kind));
}
inline bool isTabulatedKind(int kind) {
  return kElementKindTabulated[static_cast<std::size_t>(kind)];
}

/// The element's checked coefficients (InputError at its field path `w`, e.g.
/// "propulsion.feedline[0] (line)" + ".length"). `segments: auto` is resolved in `e`.
inline Coefficients prepareElement(Element& e, const PrepareContext& context,
                                   const std::string& w) {
  return visitKind(e, [&](auto kind, auto& x) { return decltype(kind)::prepare(x, context, w); });
}
inline void collectTimeScales(const Element& e, const std::string& w, std::vector<TimeScale>& out) {
  visitKind(e, [&](auto kind, const auto& x) { decltype(kind)::timeScales(x, w, out); });
}
inline double inletArea(const Element& e) {
  return visitKind(e, [](auto kind, const auto& x) { return decltype(kind)::inletArea(x); });
}
inline double inertialMass(const Element& e, double rho) {
  return visitKind(e,
                   [&](auto kind, const auto& x) { return decltype(kind)::inertialMass(x, rho); });
}
inline const std::string* ownNode(const Element& e) {
  return visitKind(e, [](auto kind, const auto& x) { return decltype(kind)::ownNode(x); });
}
inline int branchesOf(const Element& e) {
  return visitKind(e, [](auto kind, const auto& x) { return decltype(kind)::branches(x); });
}
inline bool isPump(const Element& e) {
  return visitKind(e, [](auto kind, const auto&) { return decltype(kind)::kIsPump; });
}
inline bool isTranscendental(const Element& e) {
  return visitKind(e, [](auto kind, const auto&) { return decltype(kind)::kTranscendental; });
}
inline bool isTabulated(const Element& e) {
  return visitKind(e, [](auto kind, const auto&) { return decltype(kind)::kTabulated; });
}

/// The element is lumped (no distributed line, no table): the state-space route applies.
inline bool isLumpedElement(const Element& e) { return !isTranscendental(e) && !isTabulated(e); }
/// Where a tabulated element's table came from ("" for the other kinds).
inline std::string tableSource(const Element& e) {
  return visitKind(e, [](auto kind, const auto& x) { return decltype(kind)::tableSource(x); });
}

/// The element's piece of the leading-order network (added mass), at the builder's station.
inline void addLeadingOrder(LeadingOrderBuilder& b, const Element& e, const DuctMotion& motion) {
  visitKind(e, [&](auto kind, const auto& x) { decltype(kind)::leadingOrder(b, x, motion); });
}
inline Eigen::Index leadingOrderUnknowns(const Element& e) {
  return visitKind(
      e, [](auto kind, const auto& x) { return decltype(kind)::leadingOrderUnknowns(x); });
}

/// The element's piece of the descriptor network (state space), at the station; `tag` names
/// it in the variables' names.
inline void addStateSpace(StateStation& st, const Element& e, const DuctMotion& motion,
                          const std::string& tag) {
  visitKind(e, [&](auto kind, const auto& x) { decltype(kind)::stateSpace(st, x, motion, tag); });
}
inline Eigen::Index stateVariables(const Element& e) {
  return visitKind(e, [](auto kind, const auto& x) { return decltype(kind)::stateVariables(x); });
}

/// Reads an element of the kind named `type` from its map `e` (its keys checked against the
/// kind's key table, io/model_keys.h); nullopt for an unknown type (already reported by the
/// caller's choice check) or an element with nothing usable.
template <std::size_t I = 0>
std::optional<Element> readElementOfType(std::string_view type, const io::NodeView& e,
                                         const ReadContext& context) {
  if constexpr (I == kElementKinds) {
    return std::nullopt;
  } else {
    using K = ElementKind<std::variant_alternative_t<I, Element>>;
    if (type != K::kName) return readElementOfType<I + 1>(type, e, context);
    e.allowOnlyKeys(io::modelKeys(K::kKeys));
    auto element = K::read(e, context);
    if (!element) return std::nullopt;
    return Element(std::move(*element));
  }
}

/// T of a tabulated element at s (MeasuredElementError off its axis or band, naming it
/// "<prefix>[<index>]"); the identity for the other kinds.
inline Matrix2cd tabulatedTransfer(const Element& e, Complex s, std::string_view prefix,
                                   std::size_t index) {
  return visitKind(e, [&](auto kind, const auto& x) -> Matrix2cd {
    using K = decltype(kind);
    if constexpr (K::kTabulated) {
      return K::tabulatedTransfer(x, s, prefix, index);
    } else {
      return Matrix2cd::Identity();
    }
  });
}

/// The transfer matrix of a prepared element (without the pump-motion term).
inline Matrix2cd kindTransfer(const SweepElement& e, Complex s) {
  return withKind(e.kind, [&](auto id) { return KindOf<decltype(id)>::transfer(e, s); });
}

/// One element of the backward sweep, from its outlet to its inlet.
inline void backwardStep(Downstream& w, Downstream& at_pin, const SweepElement& e, Complex s) {
  withKind(e.kind, [&](auto id) { KindOf<decltype(id)>::backward(w, at_pin, e, s); });
  backwardJoint(w, e.motion);
}

/// One element of the forward sweep, from its inlet to its outlet.
inline void forwardStep(Upstream& w, Upstream& at_pin, const SweepElement& e, Complex s) {
  forwardJoint(w, e.motion);
  withKind(e.kind, [&](auto id) { KindOf<decltype(id)>::forward(w, at_pin, e, s); });
}

}  // namespace lvstab::propulsion::detail
