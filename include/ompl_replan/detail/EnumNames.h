// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_DETAIL_ENUM_NAMES_
#define OMPL_REPLAN_DETAIL_ENUM_NAMES_

#include <cstddef>
#include <type_traits>

namespace ompl_replan::detail
{
/** \brief The name of \e value in \e names, the names of an enum's enumerators in their order from the first (value 0)
    to \e Last; \e unknown for a value outside that range. Every toString() of the library's enums is written with it,
    right below its enum:

    \code
    constexpr const char *toString(ShapeType t)
    {
        constexpr const char *names[] = {"sphere", "box", "cylinder", "capsule", "mesh"};
        return ompl_replan::detail::enumName<ShapeType::MESH>(t, names);
    }
    \endcode

    It compiles only when \e names has exactly one entry per enumerator up to \e Last: an enumerator appended to the
    enum needs \e Last moved to it, and then its name. */
template <auto Last, std::size_t N>
constexpr const char *enumName(decltype(Last) value, const char *const (&names)[N], const char *unknown = "unknown")
{
    static_assert(std::is_enum_v<decltype(Last)>, "Last is the enum's last enumerator");
    static_assert(N == static_cast<std::size_t>(Last) + 1, "one name per enumerator, from the first to Last");
    const auto index = static_cast<std::size_t>(value);
    return index < N ? names[index] : unknown;
}
}  // namespace ompl_replan::detail

#endif
