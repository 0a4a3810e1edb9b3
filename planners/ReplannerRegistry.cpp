// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/planners/ReplannerRegistry.h"

#include "ompl_replan/Exception.h"

#include "JoinedNames.h"
#include "ompl_replan/planners/AnytimeDRRT.h"
#include "ompl_replan/planners/DRRT.h"
#include "ompl_replan/planners/DRRTstar.h"
#include "ompl_replan/planners/FromScratch.h"
#include "ompl_replan/planners/MARS.h"
#include "ompl_replan/planners/MPRRT.h"

#include <map>
#include <mutex>
#include <utility>

namespace ob = ompl::base;

namespace ompl_replan::planners
{
namespace
{
/** The replanners the library provides. */
std::map<std::string, ReplannerAllocator> builtinReplanners()
{
    std::map<std::string, ReplannerAllocator> builtin;
    builtin.emplace("FromScratch", [](const ob::SpaceInformationPtr &si) { return std::make_shared<FromScratch>(si); });
    builtin.emplace("DRRT", [](const ob::SpaceInformationPtr &si) { return std::make_shared<DRRT>(si); });
    builtin.emplace("AnytimeDRRT", [](const ob::SpaceInformationPtr &si) { return std::make_shared<AnytimeDRRT>(si); });
    builtin.emplace("MARS", [](const ob::SpaceInformationPtr &si) { return std::make_shared<MARS>(si); });
    builtin.emplace("DRRTstar", [](const ob::SpaceInformationPtr &si) { return std::make_shared<DRRTstar>(si); });
    builtin.emplace("MPRRT", [](const ob::SpaceInformationPtr &si) { return std::make_shared<MPRRT>(si); });
    // Each further replanner of the library registers here with one line, like FromScratch above, under its
    // class name: "MARS", "DRRT", "AnytimeDRRT", "DRRTstar", "MPRRT".
    return builtin;
}

class Registry
{
public:
    Registry() : allocators_(builtinReplanners())
    {
    }

    ReplannerAllocator find(const std::string &name) const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        auto it = allocators_.find(name);
        return it == allocators_.end() ? ReplannerAllocator() : it->second;
    }

    void set(const std::string &name, ReplannerAllocator allocator)
    {
        std::lock_guard<std::mutex> lock(mutex_);
        allocators_[name] = std::move(allocator);
    }

    std::vector<std::string> names() const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        std::vector<std::string> result;
        result.reserve(allocators_.size());
        for (const auto &entry : allocators_)
            result.push_back(entry.first);
        return result;
    }

private:
    mutable std::mutex mutex_;
    std::map<std::string, ReplannerAllocator> allocators_;
};

Registry &registry()
{
    static Registry instance;
    return instance;
}

}  // namespace

ReplannerPtr allocateReplanner(const std::string &name, const ob::SpaceInformationPtr &si)
{
    if (!si)
        throw Exception("allocateReplanner", "no SpaceInformation given for replanner '" + name + "'");
    // Call the allocator outside the lock: it may itself use the registry.
    ReplannerAllocator allocator = registry().find(name);
    if (!allocator)
        throw Exception("allocateReplanner",
                        "unknown replanner '" + name + "'; registered: " + detail::joinedNames(registeredReplanners()));
    ReplannerPtr replanner = allocator(si);
    if (!replanner)
        throw Exception("allocateReplanner", "the allocator registered as '" + name + "' returned no replanner");
    return replanner;
}

void registerReplanner(const std::string &name, ReplannerAllocator allocator)
{
    if (name.empty())
        throw Exception("registerReplanner", "a replanner needs a non-empty name");
    if (!allocator)
        throw Exception("registerReplanner", "no allocator given for replanner '" + name + "'");
    registry().set(name, std::move(allocator));
}

std::vector<std::string> registeredReplanners()
{
    return registry().names();
}
}  // namespace ompl_replan::planners
