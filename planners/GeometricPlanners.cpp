// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/planners/GeometricPlanners.h"

#include "ompl_replan/Exception.h"

#include "JoinedNames.h"

#include <ompl/base/spaces/RealVectorStateProjections.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/est/ProjEST.h>
#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/pdst/PDST.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTXstatic.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/SORRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/stride/STRIDE.h>
#include <ompl/tools/config/MagicConstants.h>

#include <functional>
#include <map>
#include <typeinfo>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace ompl_replan::planners
{
namespace
{
using GeometricAllocator = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr &)>;

template <typename P>
GeometricAllocator plain()
{
    return [](const ob::SpaceInformationPtr &si) { return std::make_shared<P>(si); };
}

/** The identity projection of a real vector space, as OMPL's RealVectorIdentityProjectionEvaluator, which in OMPL
    1.5.2 sets its copy size in bytes where project() expects a count of values: projecting a state of a 1- or
    2-dimensional RealVectorStateSpace (the spaces that get it as their default projection) aborts on an Eigen
    assertion, or overruns the projection where assertions are off. */
class IdentityProjection : public ob::ProjectionEvaluator
{
public:
    explicit IdentityProjection(const ob::StateSpacePtr &space) : ob::ProjectionEvaluator(space)
    {
    }

    unsigned int getDimension() const override
    {
        return space_->getDimension();
    }

    void defaultCellSizes() override
    {
        const ob::RealVectorBounds &bounds = space_->as<ob::RealVectorStateSpace>()->getBounds();
        cellSizes_.resize(getDimension());
        for (unsigned int i = 0; i < cellSizes_.size(); ++i)
            cellSizes_[i] = (bounds.high[i] - bounds.low[i]) / ompl::magic::PROJECTION_DIMENSION_SPLITS;
    }

    void project(const ob::State *state, Eigen::Ref<Eigen::VectorXd> projection) const override
    {
        const double *values = state->as<ob::RealVectorStateSpace::StateType>()->values;
        for (unsigned int i = 0; i < getDimension(); ++i)
            projection[i] = values[i];
    }
};

/** Whether the default projection of \e si's space is OMPL's identity projection of a real vector space. */
bool usesIdentityProjection(const ob::SpaceInformationPtr &si)
{
    const ob::StateSpacePtr &space = si->getStateSpace();
    if (space->hasDefaultProjection())
        return dynamic_cast<const ob::RealVectorIdentityProjectionEvaluator *>(space->getDefaultProjection().get()) !=
               nullptr;
    // Not set up yet: a plain RealVectorStateSpace of up to 2 dimensions will register that projection.
    const ob::StateSpace &s = *space;
    return typeid(s) == typeid(ob::RealVectorStateSpace) && space->getDimension() <= 2;
}

/** Planners that discretize a projection get a working identity projection where OMPL's is broken. */
template <typename P>
GeometricAllocator projected()
{
    return [](const ob::SpaceInformationPtr &si)
    {
        auto planner = std::make_shared<P>(si);
        if (usesIdentityProjection(si))
            planner->setProjectionEvaluator(std::make_shared<IdentityProjection>(si->getStateSpace()));
        return planner;
    };
}

/** BIT* and ABIT* rename themselves (with a warning) when the neighbourhood does not match the name. */
template <typename P>
GeometricAllocator informedTree(bool kNearest, const char *name)
{
    return [kNearest, name](const ob::SpaceInformationPtr &si)
    {
        auto planner = std::make_shared<P>(si, name);
        planner->setUseKNearest(kNearest);
        return planner;
    };
}

const std::map<std::string, GeometricAllocator> &geometricAllocators()
{
    // Never modified after construction, so reading it needs no lock.
    static const std::map<std::string, GeometricAllocator> allocators{
        {"RRTConnect", plain<og::RRTConnect>()},
        {"RRT", plain<og::RRT>()},
        {"RRTstar", plain<og::RRTstar>()},
        {"InformedRRTstar", plain<og::InformedRRTstar>()},
        {"SORRTstar", plain<og::SORRTstar>()},
        {"RRTsharp", plain<og::RRTsharp>()},
        {"RRTXstatic", plain<og::RRTXstatic>()},
        {"LazyRRT", plain<og::LazyRRT>()},
        {"TRRT", plain<og::TRRT>()},
        {"BiTRRT", plain<og::BiTRRT>()},
        {"LBTRRT", plain<og::LBTRRT>()},
        {"BITstar", informedTree<og::BITstar>(false, "BITstar")},
        {"kBITstar", informedTree<og::BITstar>(true, "kBITstar")},
        {"ABITstar", informedTree<og::ABITstar>(false, "ABITstar")},
        {"kABITstar", informedTree<og::ABITstar>(true, "kABITstar")},
        {"AITstar", plain<og::AITstar>()},
        {"PRM", plain<og::PRM>()},
        {"PRMstar", plain<og::PRMstar>()},
        {"LazyPRM", plain<og::LazyPRM>()},
        {"LazyPRMstar", plain<og::LazyPRMstar>()},
        {"KPIECE1", projected<og::KPIECE1>()},
        {"BKPIECE1", projected<og::BKPIECE1>()},
        {"LBKPIECE1", projected<og::LBKPIECE1>()},
        {"EST", plain<og::EST>()},
        {"BiEST", plain<og::BiEST>()},
        {"ProjEST", projected<og::ProjEST>()},
        {"SBL", projected<og::SBL>()},
        {"STRIDE", projected<og::STRIDE>()},
        {"PDST", projected<og::PDST>()},
        {"FMT", plain<og::FMT>()},
        {"BFMT", plain<og::BFMT>()},
    };
    return allocators;
}

}  // namespace

ob::PlannerPtr allocateGeometricPlanner(const std::string &name, const ob::SpaceInformationPtr &si)
{
    if (!si)
        throw Exception("allocateGeometricPlanner", "no SpaceInformation given for planner '" + name + "'");
    const auto &allocators = geometricAllocators();
    auto it = allocators.find(name);
    if (it == allocators.end())
        throw Exception("allocateGeometricPlanner", "unknown geometric planner '" + name +
                                                        "'; known: " + detail::joinedNames(geometricPlannerNames()));
    return it->second(si);
}

std::vector<std::string> geometricPlannerNames()
{
    std::vector<std::string> names;
    for (const auto &entry : geometricAllocators())
        names.push_back(entry.first);
    return names;
}
}  // namespace ompl_replan::planners
