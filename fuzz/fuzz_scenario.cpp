// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// libFuzzer target: scenario YAML through tools::loadScenario(). Bad input must end in ompl_replan::Exception; any
// other exception, a crash, a hang or runaway memory is a finding (docs/fuzzing.md).
#include <ompl_replan/Exception.h>
#include <ompl_replan/tools/Scenario.h>

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#ifndef OMPL_REPLAN_FUZZ_ROBOTS
#define OMPL_REPLAN_FUZZ_ROBOTS "."
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::string text(reinterpret_cast<const char *>(data), size);
    // A scenario's plugins are shared libraries that it loads into the process: code, not input.
    if (text.find("plugins") != std::string::npos)
        return 0;
    // The loader reads files (robots, meshes relative to it): the input goes into a file of its own.
    static const std::string file = "/tmp/ompl_replan_fuzz_" + std::to_string(getpid()) + ".yaml";
    {
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out << text;
    }
    try
    {
        ompl_replan::tools::loadScenario(file, OMPL_REPLAN_FUZZ_ROBOTS);
    }
    catch (const ompl_replan::Exception &)
    {
    }
    return 0;
}
