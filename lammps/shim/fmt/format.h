// fmt/format.h — Debian 12's LAMMPS 2022 headers (error.h, utils.h) call
// fmt::make_args_checked, which fmt 9 (Debian's libfmt-dev) dropped; this
// shim, first on the include path, adds it back on top of the real header.
#pragma once
#include_next <fmt/format.h>

namespace fmt {
template <typename... Args, typename S, typename... T>
inline auto make_args_checked(const S &, const T &...args)
{
    return fmt::make_format_args(args...);
}
}  // namespace fmt
