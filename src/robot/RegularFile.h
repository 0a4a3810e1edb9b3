// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Private to the robot layer: what a model or mesh file must be before it is read.
#ifndef OMPL_REPLAN_ROBOT_REGULAR_FILE_
#define OMPL_REPLAN_ROBOT_REGULAR_FILE_

#include "ompl_replan/Exception.h"

#include <cstdint>
#include <filesystem>
#include <string>

namespace ompl_replan::robot
{
/** Throws ompl_replan::Exception, naming \e what and \e filename, unless the file is a regular file (not a directory,
    a device such as /dev/zero or a pipe, which a reader would wait on or read for ever) of at most \e maxBytes. */
inline void requireRegularFile(const std::string &filename, const std::string &what, std::uintmax_t maxBytes)
{
    std::error_code error;
    const std::filesystem::file_status status = std::filesystem::status(filename, error);
    if (error || !std::filesystem::exists(status))
        throw Exception("cannot read " + what + " '" + filename + "': it does not exist or is not readable");
    if (std::filesystem::is_directory(status))
        throw Exception("cannot read " + what + " '" + filename + "': it is a directory");
    if (!std::filesystem::is_regular_file(status))
        throw Exception("cannot read " + what + " '" + filename + "': not a regular file (a device, pipe or socket)");
    const std::uintmax_t size = std::filesystem::file_size(filename, error);
    if (error || size > maxBytes)
        throw Exception("cannot read " + what + " '" + filename + "': larger than " + std::to_string(maxBytes >> 20) +
                        " MiB");
}
}  // namespace ompl_replan::robot

#endif
