#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace lasergrasp::core {

/// The paper's eight household object kinds.
enum class ObjectKind { Banana, Orange, Ball, Toy, Mouse, Cup, Fork, Spoon };

/// All kinds, in the paper's order.
inline constexpr std::array<ObjectKind, 8> kAllObjectKinds = {
    ObjectKind::Banana, ObjectKind::Orange, ObjectKind::Ball, ObjectKind::Toy,
    ObjectKind::Mouse,  ObjectKind::Cup,    ObjectKind::Fork, ObjectKind::Spoon};

/// Lower-case name of a kind ("banana", ...).
std::string kindName(ObjectKind kind);

/// The kind with the given lower-case name, if there is one.
std::optional<ObjectKind> kindFromName(std::string_view name);

}  // namespace lasergrasp::core
