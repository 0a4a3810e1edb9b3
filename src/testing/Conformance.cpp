// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The one-line form of the conformance suite (ReplannerConformance.h): replanners from plugins; and the recorder of
// intermediate paths.
#include "ompl_replan/planners/ReplannerPlugin.h"
#include "ompl_replan/testing/ReplannerConformance.h"

#include <cmath>
#include <sstream>

namespace ompl_replan::test
{
planners::ReplannerAllocator fromPlugin(const std::string &file, const std::string &name)
{
    return [file, name](const ompl::base::SpaceInformationPtr &si)
    {
        planners::loadReplannerPlugin(file);  // loads it on the first call only
        return planners::allocateReplanner(name, si);
    };
}

namespace
{
std::string describe(const std::vector<double> &values)
{
    std::ostringstream out;
    out.precision(17);
    out << "(";
    for (std::size_t i = 0; i < values.size(); ++i)
        out << (i > 0 ? ", " : "") << values[i];
    out << ")";
    return out.str();
}
}  // namespace

IntermediatePathRecorder::IntermediatePathRecorder(const PointScene &scene, ompl::base::ProblemDefinitionPtr pdef)
  : scene_(scene), pdef_(std::move(pdef))
{
    pdef_->setIntermediateSolutionCallback(
        [this](const ompl::base::Planner *, const std::vector<const ompl::base::State *> &states,
               const ompl::base::Cost cost)
        {
            Report report;
            for (const ompl::base::State *state : states)
                report.states.push_back(scene_.values(state));
            report.cost = cost.value();
            report.revision = scene_.getRevision();
            std::lock_guard<std::mutex> lock(mutex_);
            if (!running_)
                ++late_;
            reports_.push_back(std::move(report));
        });
}

IntermediatePathRecorder::~IntermediatePathRecorder()
{
    pdef_->setIntermediateSolutionCallback(ompl::base::ReportIntermediateSolutionFn());
}

void IntermediatePathRecorder::beginCall()
{
    std::lock_guard<std::mutex> lock(mutex_);
    reports_.clear();
    running_ = true;
}

void IntermediatePathRecorder::endCall()
{
    std::lock_guard<std::mutex> lock(mutex_);
    running_ = false;
}

std::vector<IntermediatePathRecorder::Report> IntermediatePathRecorder::reports() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    return reports_;
}

std::size_t IntermediatePathRecorder::lateReports() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    return late_;
}

::testing::AssertionResult IntermediatePathRecorder::checkCall(const std::vector<double> &configuration,
                                                               const ompl::base::Goal &goal, std::uint64_t revision,
                                                               double bound,
                                                               const ompl::geometric::PathGeometric *final,
                                                               bool mustReport) const
{
    constexpr double COST_TOLERANCE = 1e-9;
    const std::vector<Report> all = reports();
    double previous = bound;
    for (std::size_t r = 0; r < all.size(); ++r)
    {
        const Report &report = all[r];
        if (report.states.empty())
            return ::testing::AssertionFailure() << "report " << r << " has no states";
        if (report.states.front() != configuration)
            return ::testing::AssertionFailure() << "report " << r << " starts at " << describe(report.states.front())
                                                 << ", not exactly at " << describe(configuration);
        if (report.revision != revision)
            return ::testing::AssertionFailure()
                   << "report " << r << " came on revision " << report.revision << ", not " << revision;
        const std::shared_ptr<ompl::geometric::PathGeometric> path = makePath(scene_, report.states);
        if (!goal.isSatisfied(path->getState(path->getStateCount() - 1)))
            return ::testing::AssertionFailure()
                   << "report " << r << " ends at " << describe(report.states.back()) << ", not in the goal";
        const ::testing::AssertionResult free = scene_.pathFree(*path);
        if (!free)
            return ::testing::AssertionFailure() << "report " << r << ": " << free.message();
        const double length = path->length();
        if (!(std::abs(length - report.cost) <= COST_TOLERANCE * std::max(1.0, length)))
            return ::testing::AssertionFailure()
                   << "report " << r << " came with cost " << report.cost << " for a path of length " << length;
        if (!(report.cost < previous))
            return ::testing::AssertionFailure() << "report " << r << " costs " << report.cost << ", not less than "
                                                 << previous << (r == 0 ? " (the current path)" : " (the one before)");
        previous = report.cost;
    }
    if (final != nullptr)
    {
        if (mustReport && all.empty())
            return ::testing::AssertionFailure() << "a path was returned, and none was reported before";
        if (!all.empty() && !(final->length() <= previous * (1.0 + COST_TOLERANCE)))
            return ::testing::AssertionFailure() << "the returned path is " << final->length()
                                                 << " long, longer than the last reported one (" << previous << ")";
    }
    return ::testing::AssertionSuccess() << all.size() << " reports";
}
}  // namespace ompl_replan::test
