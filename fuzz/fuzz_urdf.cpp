// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// libFuzzer target: URDF text through RobotModel::fromUrdfString(). Bad input must end in ompl_replan::Exception;
// any other exception, a crash, a hang or runaway memory is a finding (docs/fuzzing.md).
#include <ompl_replan/Exception.h>
#include <ompl_replan/robot/RobotModel.h>

#include <cstddef>
#include <cstdint>
#include <string>

#ifndef OMPL_REPLAN_FUZZ_RESOURCES
#define OMPL_REPLAN_FUZZ_RESOURCES "."
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::string xml(reinterpret_cast<const char *>(data), size);
    try
    {
        // Meshes resolve against the test resources (a few small meshes), as a robot package's would.
        ompl_replan::robot::RobotModel::fromUrdfString(xml, {}, OMPL_REPLAN_FUZZ_RESOURCES, "fuzz.urdf");
    }
    catch (const ompl_replan::Exception &)
    {
    }
    return 0;
}
