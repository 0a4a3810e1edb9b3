// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Shared libraries that the plugin loader must refuse, one per definition of BROKEN_PLUGIN_KIND:
// 1 no entry point, 2 an entry point of another plugin ABI version, 3 an entry point that throws.
#include <ompl_replan/planners/ReplannerPlugin.h>

#include <stdexcept>

#if BROKEN_PLUGIN_KIND == 1
extern "C" __attribute__((visibility("default"))) int ompl_replan_not_an_entry_point()
{
    return 0;
}
#elif BROKEN_PLUGIN_KIND == 2
extern "C" __attribute__((visibility("default"))) unsigned int ompl_replan_register_replanners(unsigned int, void *)
{
    return OMPL_REPLAN_PLUGIN_ABI_VERSION + 1;  // as if built against other headers: registers nothing
}
#elif BROKEN_PLUGIN_KIND == 3
OMPL_REPLAN_PLUGIN(registrar)
{
    registrar.add("NeverRegistered", [](const ompl::base::SpaceInformationPtr &) { return nullptr; });
    throw std::runtime_error("the example failure of a plugin");
}
#endif
