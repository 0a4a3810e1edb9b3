// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_PLANNERS_REPLANNER_PLUGIN_
#define OMPL_REPLAN_PLANNERS_REPLANNER_PLUGIN_

#include "ompl_replan/planners/ReplannerRegistry.h"

#include <memory>
#include <string>
#include <utility>
#include <vector>

/** \file
    Replanners from shared libraries built outside the project (docs/newReplanner.md, "As a plugin").

    A plugin defines one exported function, ompl_replan_register_replanners(), always through the macro:

    \code
    #include <ompl_replan/planners/ReplannerPlugin.h>

    OMPL_REPLAN_PLUGIN(registrar)
    {
        registrar.add<MyReplanner>("MyReplanner");   // a class with a (const ob::SpaceInformationPtr &) constructor
        registrar.add("MyOtherReplanner", [](const ompl::base::SpaceInformationPtr &si) { ... });
    }
    \endcode

    and is built as a shared library (CMake: add_library(my_plugin MODULE ...) linked to ompl_replan::ompl_replan).
    loadReplannerPlugin() (the benchmark tool's and demo_replanning's --plugin, a scenario's plugins: key) loads it
    and registers its replanners under those names. */

/** \brief The plugin interface's version. A plugin built against headers of another version is refused with an
    error that names both; rebuild it against the installed ompl_replan. Bumped with every change of the classes
    a plugin shares with the library (Replanner, ReplanRequest, ReplanResult, PluginRegistrar, and the collision
    and robot classes they hand over). 2: Replanner counts the replan() calls; the snapshot motion validators'
    checkSegment() takes whether the check is counted. 3: collision::CheckerOptions::sphereKernels, and
    robot::RobotModel keeps its z-axis joints for FK. 4: the snapshot motion validators' checkSegment() takes the
    motion's collision::FCLStateValidityChecker::MotionCount (the checker's budget taken one state at a time). */
#define OMPL_REPLAN_PLUGIN_ABI_VERSION 4u

/** \brief The name of the entry point the loader looks up. */
#define OMPL_REPLAN_PLUGIN_ENTRY_POINT "ompl_replan_register_replanners"

namespace ompl_replan::planners
{
/** \brief What a plugin's entry point receives: the replanners it adds are registered (registerReplanner())
    once the entry point has returned, all of them, or none when it throws. */
class PluginRegistrar
{
public:
    /** \brief Adds \e allocator under \e name. Throws ompl_replan::Exception for an empty name, an empty allocator
        or a name added twice. */
    void add(const std::string &name, ReplannerAllocator allocator);

    /** \brief Adds \e R (constructed from the SpaceInformation) under \e name. */
    template <typename R>
    void add(const std::string &name)
    {
        add(name, [](const ompl::base::SpaceInformationPtr &si) { return std::make_shared<R>(si); });
    }

    /** \brief The replanners added so far, in order. */
    const std::vector<std::pair<std::string, ReplannerAllocator>> &getReplanners() const
    {
        return replanners_;
    }

private:
    std::vector<std::pair<std::string, ReplannerAllocator>> replanners_;
};

/** \brief Loads the plugin \e file (dlopen with RTLD_NOW; it stays loaded for the life of the process), calls its
    entry point and registers the replanners it added. Returns their names. Loading a file already loaded (the
    same file by any path) registers nothing more and returns the same names.

    Throws ompl_replan::Exception naming \e file when it does not exist, is a directory, cannot be loaded
    (dlerror()'s text: not a shared object, a missing library or symbol), has no entry point, was built against
    another OMPL_REPLAN_PLUGIN_ABI_VERSION, when its entry point throws (with the exception's text), or when a name
    it adds is registered already. Nothing is registered then. Thread-safe. */
std::vector<std::string> loadReplannerPlugin(const std::string &file);
}  // namespace ompl_replan::planners

/** \brief The plugin's entry point, which OMPL_REPLAN_PLUGIN() defines: when \e hostAbiVersion equals the plugin's
    OMPL_REPLAN_PLUGIN_ABI_VERSION, fills the ompl_replan::planners::PluginRegistrar that \e registrar points to;
    always returns the plugin's OMPL_REPLAN_PLUGIN_ABI_VERSION. Exceptions are passed on to the loader. */
extern "C" unsigned int ompl_replan_register_replanners(unsigned int hostAbiVersion, void *registrar);

/** \brief Defines the plugin's entry point; the braces that follow are the body of a function of
    ompl_replan::planners::PluginRegistrar &\e registrar. Use it once per shared library. */
#define OMPL_REPLAN_PLUGIN(registrar)                                                                                \
    static void ompl_replan_plugin_register(::ompl_replan::planners::PluginRegistrar &registrar);                    \
    extern "C" __attribute__((visibility("default"))) unsigned int ompl_replan_register_replanners(                  \
        unsigned int hostAbiVersion, void *registrarPointer)                                                         \
    {                                                                                                                \
        if (hostAbiVersion == OMPL_REPLAN_PLUGIN_ABI_VERSION)                                                        \
            ompl_replan_plugin_register(*static_cast<::ompl_replan::planners::PluginRegistrar *>(registrarPointer)); \
        return OMPL_REPLAN_PLUGIN_ABI_VERSION;                                                                       \
    }                                                                                                                \
    static void ompl_replan_plugin_register(::ompl_replan::planners::PluginRegistrar &registrar)

#endif
