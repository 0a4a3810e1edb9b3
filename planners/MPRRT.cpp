// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/planners/MPRRT.h"

#include "ompl_replan/Exception.h"
#include "ompl_replan/planners/GeometricPlanners.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalRegion.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/String.h>

#include <algorithm>
#include <array>
#include <exception>
#include <limits>
#include <mutex>
#include <sstream>
#include <system_error>
#include <thread>
#include <utility>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace ompl_replan::planners
{
namespace
{
// The number of parallel plannings in OpenMORE's benchmark configurations (MPRRT/n_threads_replan).
constexpr unsigned int REFERENCE_THREADS = 5;
// A path this close (relatively) to the distance to the goal cannot be improved.
constexpr double LOWER_BOUND_TOLERANCE = 1e-9;

unsigned int hardwareThreads()
{
    const unsigned int count = std::thread::hardware_concurrency();
    return count == 0 ? 1 : count;
}

/** Forwards to a GoalSampleableRegion that several planners share. The queries (isSatisfied(), distanceGoal())
    are const and, by OMPL's rule, thread-safe; the sampling calls may change the goal (GoalStates::sampleGoal()
    advances a counter), so they are serialized. */
class SharedGoal : public ob::GoalSampleableRegion
{
public:
    explicit SharedGoal(ob::GoalPtr goal)
      : ob::GoalSampleableRegion(goal->getSpaceInformation())
      , goal_(std::move(goal))
      , region_(static_cast<const ob::GoalSampleableRegion *>(goal_.get()))
    {
        type_ = goal_->getType();
        threshold_ = region_->getThreshold();
    }

    bool isSatisfied(const ob::State *st) const override
    {
        return goal_->isSatisfied(st);
    }
    bool isSatisfied(const ob::State *st, double *distance) const override
    {
        return goal_->isSatisfied(st, distance);
    }
    double distanceGoal(const ob::State *st) const override
    {
        return region_->distanceGoal(st);
    }
    bool isStartGoalPairValid(const ob::State *start, const ob::State *goal) const override
    {
        return goal_->isStartGoalPairValid(start, goal);
    }
    void sampleGoal(ob::State *st) const override
    {
        std::lock_guard<std::mutex> lock(mutex_);
        region_->sampleGoal(st);
    }
    unsigned int maxSampleCount() const override
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return region_->maxSampleCount();
    }
    bool couldSample() const override
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return region_->couldSample();
    }
    void print(std::ostream &out) const override
    {
        goal_->print(out);
    }

private:
    ob::GoalPtr goal_;
    const ob::GoalSampleableRegion *region_;
    mutable std::mutex mutex_;
};

/** The goal to give the workers: \e goal itself unless it can be sampled. */
ob::GoalPtr shareable(const ob::GoalPtr &goal)
{
    if (dynamic_cast<const ob::GoalSampleableRegion *>(goal.get()) != nullptr)
        return std::make_shared<SharedGoal>(goal);
    return goal;
}

/** The tree of OMPL's RRT, read through a pointer to its protected member named in a derived class (never
    instantiated), so that its size costs O(1): a PlannerData costs microseconds per vertex, too much once the
    termination condition is true. */
struct RRTTree : og::RRT
{
    static std::size_t size(const og::RRT &planner)
    {
        const auto &tree = planner.*(&RRTTree::nn_);
        return tree ? tree->size() : 0;
    }
};

/** The same for the two trees of OMPL's RRTConnect. */
struct RRTConnectTrees : og::RRTConnect
{
    static std::size_t size(const og::RRTConnect &planner)
    {
        const auto &start = planner.*(&RRTConnectTrees::tStart_);
        const auto &goal = planner.*(&RRTConnectTrees::tGoal_);
        return (start ? start->size() : 0) + (goal ? goal->size() : 0);
    }
};

/** Vertices in \e planner's graph: O(1) for RRT and RRTConnect, through a PlannerData for the others. */
std::size_t graphSize(const ob::Planner &planner, const ob::SpaceInformationPtr &si)
{
    if (const auto *rrt = dynamic_cast<const og::RRT *>(&planner))
        return RRTTree::size(*rrt);
    if (const auto *connect = dynamic_cast<const og::RRTConnect *>(&planner))
        return RRTConnectTrees::size(*connect);
    ob::PlannerData data(si);
    planner.getPlannerData(data);
    return data.numVertices();
}

/** Joins every joinable thread of a vector when it goes out of scope. */
class JoinAll
{
public:
    explicit JoinAll(std::vector<std::thread> &threads) : threads_(threads)
    {
    }
    JoinAll(const JoinAll &) = delete;
    JoinAll &operator=(const JoinAll &) = delete;
    ~JoinAll()
    {
        for (std::thread &thread : threads_)
            if (thread.joinable())
                thread.join();
    }

private:
    std::vector<std::thread> &threads_;
};

/** \e value with all its digits, for PlannerData properties ("inf" for infinity, as ompl::toString()). */
std::string exactString(double value)
{
    std::ostringstream out;
    out.precision(std::numeric_limits<double>::max_digits10);
    out << value;
    return out.str();
}

ReplanResult withStatus(ReplanResult result, ReplanStatus status)
{
    result.status = status;
    return result;
}
}  // namespace

/** One parallel planner. Between the launch and the join only its own thread touches it; the main thread reads
    it after the join. */
struct MPRRT::Worker
{
    /** What all workers of a search share: read-only, but for the atomic stop flag. */
    struct Context
    {
        const ob::SpaceInformationPtr &si;
        const ob::PlannerTerminationCondition &outer;
        std::atomic<bool> &stop;
        double lowerBound;
        bool simplify;
        bool restart;
        /** Where every path a worker finds goes at once (thread-safe); the configuration it must start at exactly
            (null in solve()), and the replanner whose startAtConfiguration() makes it so. */
        IntermediatePaths &reports;
        const ob::State *configuration;
        const MPRRT &planner;

        /** Hands \e path (valid on the call's snapshot) to the reports, from the configuration. */
        void report(const og::PathGeometric &path) const
        {
            if (!reports.listening())
                return;
            if (configuration == nullptr)
            {
                reports.report(path);
                return;
            }
            og::PathGeometric fromConfiguration(path);
            if (planner.startAtConfiguration(fromConfiguration, configuration))
                reports.report(fromConfiguration);
        }
    };

    /** The run and the best take turns in these two slots (only the first is allocated without restarts). */
    std::array<Slot, 2> slots;
    /** The slot holding the tree of the best path (or the best approximation), -1 for none. */
    int best{-1};
    /** The shortest exact path, or null. */
    std::shared_ptr<og::PathGeometric> path;
    /** Without an exact path: the approximate path closest to the goal, or null. */
    std::shared_ptr<og::PathGeometric> approximate;
    double approximateDifference{std::numeric_limits<double>::infinity()};
    /** A status of the inner planner that is neither a solution nor a timeout. */
    ob::PlannerStatus error{ob::PlannerStatus::UNKNOWN};
    ThreadReport report;
    /** Vertices of the trees thrown away. */
    std::size_t removed{0};
    std::exception_ptr exception;
    /** Trees of the previous call to free first. */
    std::vector<Slot> retired;

    /** Plans (again and again with restarts) until the termination condition. Never throws: an exception is
        kept for the main thread, and stops the other workers. */
    void work(const Context &context) noexcept
    {
        report.started = true;
        try
        {
            retired.clear();
            std::size_t &iterations = report.iterations;
            const ob::PlannerTerminationCondition ptc(
                [&iterations, &context]
                {
                    ++iterations;
                    if (context.stop.load(std::memory_order_relaxed))
                        return true;
                    if (!context.outer())
                        return false;
                    context.stop.store(true, std::memory_order_relaxed);
                    return true;
                });
            std::array<bool, 2> used{};
            while (!ptc)
            {
                const int index = best == 0 ? 1 : 0;
                Slot &run = slots[index];
                if (!run.planner)
                    break;
                if (used[index])
                {
                    run.planner->clear();
                    run.problem->clearSolutionPaths();
                    // Freeing a tree takes a while, in which another worker may spend the last of a work budget: a
                    // run started then would have its start state refused, and the inner planner would report it
                    // invalid. So the termination condition is looked at again, right before the run.
                    if (ptc)
                        break;
                }
                used[index] = true;
                ob::PlannerStatus status = run.planner->solve(ptc);
                // A run can still start just before another worker spends the budget; its start state refused then
                // is the end of the budget, not an invalid start (replan() and solve() checked it before).
                if (status == ob::PlannerStatus::INVALID_START && ptc)
                    status = ob::PlannerStatus::TIMEOUT;
                ++report.runs;
                run.vertices = graphSize(*run.planner, context.si);
                report.vertices += run.vertices;
                if (take(run, status, context, ptc))
                {
                    if (best >= 0)
                        removed += slots[best].vertices;
                    best = index;
                }
                else
                    removed += run.vertices;
                if (error != ob::PlannerStatus::UNKNOWN || !context.restart)
                    break;
            }
        }
        catch (...)
        {
            exception = std::current_exception();
            context.stop.store(true);
        }
    }

    /** Takes what a run found; true when the run's tree is now the worker's best. */
    bool take(const Slot &run, const ob::PlannerStatus &status, const Context &context,
              const ob::PlannerTerminationCondition &ptc)
    {
        if (status == ob::PlannerStatus::EXACT_SOLUTION)
        {
            if (auto candidate = solution(run, context, ptc))
            {
                ++report.solutions;
                const double length = candidate->length();
                if (length <= context.lowerBound * (1.0 + LOWER_BOUND_TOLERANCE))
                    context.stop.store(true);  // nothing shorter exists
                if (!(length < report.bestLength))
                    return false;
                report.bestLength = length;
                path = std::move(candidate);
                approximate.reset();
                return true;
            }
        }
        if (path)
            return false;
        if (status == ob::PlannerStatus::APPROXIMATE_SOLUTION)
        {
            auto found = std::dynamic_pointer_cast<og::PathGeometric>(run.problem->getSolutionPath());
            const double difference = run.problem->getSolutionDifference();
            if (!found || (approximate && !(difference < approximateDifference)))
                return best < 0;
            approximate = std::make_shared<og::PathGeometric>(*found);
            approximateDifference = difference;
            return true;
        }
        if (status != ob::PlannerStatus::TIMEOUT && status != ob::PlannerStatus::EXACT_SOLUTION)
            error = status;
        return best < 0;  // keep some tree to export
    }

    /** The run's exact path, shortcut when asked and when the shortcut path passes a full re-check. */
    static std::shared_ptr<og::PathGeometric> solution(const Slot &run, const Context &context,
                                                       const ob::PlannerTerminationCondition &ptc)
    {
        auto found = std::dynamic_pointer_cast<og::PathGeometric>(run.problem->getSolutionPath());
        if (!found || found->getStateCount() == 0)
            return nullptr;
        auto candidate = std::make_shared<og::PathGeometric>(*found);
        context.report(*candidate);  // at once, before the time goes to shortcutting it
        if (context.simplify && candidate->getStateCount() > 2)
        {
            og::PathSimplifier simplifier(context.si);
            // Shortcuts hug obstacles, and a discrete motion check can pass a segment that clips a corner between
            // two of its samples while another split of the same line does not: keep a changed path only if it
            // passes a full re-check before the termination condition, else the planner's own path.
            if (shortcutInRounds(simplifier, *candidate, ptc))
            {
                if (planners::pathValid(*context.si, *candidate, ptc))
                    context.report(*candidate);
                else
                    candidate = std::make_shared<og::PathGeometric>(*found);
            }
        }
        return candidate;
    }
};

MPRRT::MPRRT(const ob::SpaceInformationPtr &si)
  : Replanner(si, "MPRRT"), threads_(std::min(REFERENCE_THREADS, hardwareThreads()))
{
    declareParam<unsigned int>("threads", this, &MPRRT::setThreads, &MPRRT::getThreads, "0:1:64");
    declareParam<std::string>("inner_planner", this, &MPRRT::setInnerPlanner, &MPRRT::getInnerPlannerName);
    declareParam<double>("range", this, &MPRRT::setRange, &MPRRT::getRange, "0.:1.:10000.");
    declareParam<bool>("simplify", this, &MPRRT::setSimplify, &MPRRT::getSimplify, "0,1");
    declareParam<bool>("restart", this, &MPRRT::setRestart, &MPRRT::getRestart, "0,1");
    declareParam<bool>("continuous", this, &MPRRT::setContinuous, &MPRRT::getContinuous, "0,1");
    setContinuous(true);
    setInnerPlanner(innerName_);
}

MPRRT::~MPRRT() = default;

unsigned int MPRRT::numThreads() const
{
    return threads_ == 0 ? hardwareThreads() : threads_;
}

void MPRRT::setInnerPlanner(const std::string &plannerName)
{
    const ob::PlannerPtr planner = allocateGeometricPlanner(plannerName, si_);  // throws for unknown names
    innerName_ = plannerName;

    // What this planner can do is what the inner planner can do, in parallel, and every worker reports the paths it
    // finds (IntermediatePaths) as it finds them.
    specs_ = planner->getSpecs();
    specs_.multithreaded = true;
    specs_.canReportIntermediateSolutions = true;
}

void MPRRT::setRange(double range)
{
    if (range < 0.0)
        throw Exception(getName(), "range must not be negative (got " + ompl::toString(range) + ")");
    range_ = range;
}

MPRRT::Slot MPRRT::makeSlot(const std::vector<const ob::State *> &starts, const ob::GoalPtr &goal,
                            const ob::OptimizationObjectivePtr &objective) const
{
    Slot slot;
    slot.planner = allocateGeometricPlanner(innerName_, si_);
    if (range_ > 0.0 && slot.planner->params().hasParam("range"))
        slot.planner->params().setParam("range", ompl::toString(range_));
    slot.problem = std::make_shared<ob::ProblemDefinition>(si_);
    for (const ob::State *start : starts)
        slot.problem->addStartState(start);
    slot.problem->setGoal(goal);
    if (objective)
        slot.problem->setOptimizationObjective(objective);
    slot.planner->setProblemDefinition(slot.problem);
    // Here, not in the worker: some planners set up objects of the SpaceInformation (projections).
    slot.planner->setup();
    return slot;
}

double MPRRT::lowerBound(const ob::State *state) const
{
    if (!si_->getStateSpace()->isMetricSpace())
        return 0.0;
    const auto *region = dynamic_cast<const ob::GoalRegion *>(pdef_->getGoal().get());
    if (region == nullptr)
        return 0.0;
    return std::max(0.0, region->distanceGoal(state) - region->getThreshold());
}

bool MPRRT::keptFits(const std::vector<const ob::State *> &starts, const ob::OptimizationObjectivePtr &objective) const
{
    if (!kept_.planner || kept_.goal != pdef_->getGoal().get() || kept_.objective != objective.get() ||
        kept_.problem->getStartStateCount() != starts.size())
        return false;
    for (std::size_t i = 0; i < starts.size(); ++i)
        if (!si_->equalStates(kept_.problem->getStartState(static_cast<unsigned int>(i)), starts[i]))
            return false;
    return true;
}

std::size_t MPRRT::retireKept()
{
    const std::size_t vertices = kept_.vertices;
    if (kept_.planner)
        retired_.push_back(std::move(kept_));
    kept_ = Slot();
    return vertices;
}

MPRRT::Search MPRRT::search(const std::vector<const ob::State *> &starts, const ob::GoalPtr &goal,
                            const ob::OptimizationObjectivePtr &objective, double lowerBound,
                            const ob::PlannerTerminationCondition &ptc, Slot resumed, IntermediatePaths &reports,
                            const ob::State *configuration)
{
    reports_.clear();
    bestThread_ = -1;

    const unsigned int count = numThreads();
    const ob::GoalPtr shared = shareable(goal);
    const bool resuming = resumed.planner != nullptr;
    std::vector<Worker> workers(count);
    for (Worker &worker : workers)
    {
        worker.slots[0] = resuming && &worker == &workers[0] ? std::move(resumed) : makeSlot(starts, shared, objective);
        if (restart_)
            worker.slots[1] = makeSlot(starts, shared, objective);
        for (Slot &slot : worker.slots)
        {
            slot.goal = goal.get();
            slot.objective = objective.get();
        }
    }
    for (std::size_t i = 0; i < retired_.size(); ++i)
        workers[i % count].retired.push_back(std::move(retired_[i]));
    retired_.clear();

    std::atomic<bool> stop{false};
    const Worker::Context context{si_, ptc, stop, lowerBound, simplify_, restart_, reports, configuration, *this};
    {
        std::vector<std::thread> threads;
        threads.reserve(count - 1);
        const JoinAll joinAll(threads);
        for (unsigned int i = 1; i < count; ++i)
        {
            try
            {
                threads.emplace_back([&worker = workers[i], &context] { worker.work(context); });
            }
            catch (const std::system_error &e)
            {
                OMPL_WARN("%s: could not start thread %u of %u (%s); planning with %u", getName().c_str(), i + 1, count,
                          e.what(), i);
                break;
            }
        }
        workers[0].work(context);
    }

    // Merge the workers' results, now that they are all joined.
    Search result;
    std::exception_ptr exception;
    int exact = -1;
    int approximate = -1;
    int anyTree = -1;
    for (unsigned int i = 0; i < count; ++i)
    {
        const Worker &worker = workers[i];
        const int index = static_cast<int>(i);
        reports_.push_back(worker.report);
        result.statistics.iterations += worker.report.iterations;
        result.statistics.nodesAdded += worker.report.vertices;
        result.statistics.nodesRemoved += worker.removed;
        if (worker.exception && !exception)
            exception = worker.exception;
        if (worker.path && (exact < 0 || worker.report.bestLength < workers[exact].report.bestLength))
            exact = index;
        if (worker.approximate &&
            (approximate < 0 || worker.approximateDifference < workers[approximate].approximateDifference))
            approximate = index;
        if (worker.best >= 0 && anyTree < 0)
            anyTree = index;
        if (result.error == ob::PlannerStatus::UNKNOWN)
            result.error = worker.error;
    }
    if (exception)
        std::rethrow_exception(exception);

    // The tree of the best path is kept; without an exact path, a resumed tree (the first worker's) stays kept, as it
    // holds the most work. The other trees are retired, to be freed by the next call's workers rather than here,
    // after the termination condition.
    if (resuming && workers[0].best < 0)
        workers[0].best = 0;  // the resumed tree, which the first worker had no turn to grow
    const int keep = exact >= 0 ? exact : (resuming ? 0 : (approximate >= 0 ? approximate : anyTree));
    for (unsigned int i = 0; i < count; ++i)
    {
        Worker &worker = workers[i];
        if (worker.best >= 0 && static_cast<int>(i) != keep)
            result.statistics.nodesRemoved += worker.slots[worker.best].vertices;
        for (int j = 0; j < 2; ++j)
        {
            if (!worker.slots[j].planner)
                continue;
            if (static_cast<int>(i) == keep && j == worker.best)
                kept_ = std::move(worker.slots[j]);
            else
                retired_.push_back(std::move(worker.slots[j]));
        }
    }
    if (exact >= 0)
    {
        result.path = workers[exact].path;
        bestThread_ = exact;
    }
    else if (approximate >= 0)
    {
        result.approximate = workers[approximate].approximate;
        result.approximateDifference = workers[approximate].approximateDifference;
    }
    return result;
}

ob::PlannerStatus MPRRT::solve(const ob::PlannerTerminationCondition &ptc)
{
    checkValidity();
    pis_.restart();
    std::vector<const ob::State *> starts;
    double bound = std::numeric_limits<double>::infinity();
    while (const ob::State *start = pis_.nextStart())
    {
        starts.push_back(start);
        bound = std::min(bound, lowerBound(start));
    }
    if (starts.empty())
    {
        OMPL_ERROR("%s: there are no valid start states", getName().c_str());
        return ob::PlannerStatus::INVALID_START;
    }

    // OMPL's contract: a solve() after another on the same problem goes on with the tree it kept.
    const ob::OptimizationObjectivePtr objective =
        pdef_->hasOptimizationObjective() ? pdef_->getOptimizationObjective() : nullptr;
    Slot resumed;
    if (keptFits(starts, objective))
        resumed = std::exchange(kept_, Slot());
    else
        retireKept();
    IntermediatePaths reports(*this);
    const Search found = search(starts, pdef_->getGoal(), objective, bound, ptc, std::move(resumed), reports, nullptr);
    if (found.path)
    {
        ob::PlannerSolution solution(found.path);
        solution.setPlannerName(getName());
        if (objective)
        {
            solution.cost_ = found.path->cost(objective);
            solution.optimized_ = objective->isSatisfied(solution.cost_);
        }
        pdef_->addSolutionPath(solution);
        return ob::PlannerStatus::EXACT_SOLUTION;
    }
    if (found.approximate)
    {
        pdef_->addSolutionPath(found.approximate, true, found.approximateDifference, getName());
        return ob::PlannerStatus::APPROXIMATE_SOLUTION;
    }
    if (found.error != ob::PlannerStatus::UNKNOWN)
        return found.error;
    return ob::PlannerStatus::TIMEOUT;
}

ReplanResult MPRRT::replan(const ReplanRequest &request, const ob::PlannerTerminationCondition &ptc)
{
    startReplan(request);

    // Nothing is reused: the tree kept from the last call goes first.
    ReplanResult result;
    result.statistics.nodesRemoved = retireKept();
    reports_.clear();
    bestThread_ = -1;

    const ob::State *configuration = request.configuration();
    if (!si_->satisfiesBounds(configuration) || !si_->isValid(configuration))
    {
        OMPL_DEBUG("%s: the replanning configuration is invalid", getName().c_str());
        return withStatus(result, ReplanStatus::FAILED);
    }

    const bool obstructed = request.obstructed();
    const double currentCost = request.cost();
    const double bound = lowerBound(configuration);
    if (!obstructed && currentCost <= bound * (1.0 + LOWER_BOUND_TOLERANCE))
        return withStatus(result, ReplanStatus::KEPT_PATH);

    const ob::OptimizationObjectivePtr objective =
        pdef_->hasOptimizationObjective() ? pdef_->getOptimizationObjective() : nullptr;
    // Each worker's paths go out as it finds them; on a free request only those shorter than the current path (the
    // call returns KEPT_PATH otherwise). All reports come before the workers are joined.
    IntermediatePaths reports(*this);
    if (!obstructed)
        reports.setLengthBound(currentCost);
    const Search found =
        search({configuration}, pdef_->getGoal(), objective, bound, ptc, Slot(), reports, configuration);
    result.statistics.iterations = found.statistics.iterations;
    result.statistics.nodesAdded = found.statistics.nodesAdded;
    result.statistics.nodesRemoved += found.statistics.nodesRemoved;
    if (!found.path)
    {
        if (!obstructed)
            return withStatus(result, ReplanStatus::KEPT_PATH);
        return withStatus(result,
                          found.error != ob::PlannerStatus::UNKNOWN ? ReplanStatus::FAILED : ReplanStatus::TIMEOUT);
    }

    // The path must start exactly at the configuration (see startAtConfiguration()).
    auto path = std::make_shared<og::PathGeometric>(*found.path);
    if (!startAtConfiguration(*path, configuration))
        return withStatus(result, ReplanStatus::FAILED);

    if (!obstructed && !(path->length() < currentCost))
        return withStatus(result, ReplanStatus::KEPT_PATH);

    OMPL_DEBUG("%s: new path of %u states from thread %d of %zu", getName().c_str(), path->getStateCount(), bestThread_,
               reports_.size());
    result.path = std::move(path);
    return withStatus(std::move(result), ReplanStatus::NEW_PATH);
}

void MPRRT::clear()
{
    Replanner::clear();
    kept_ = Slot();
    retired_.clear();
    reports_.clear();
    bestThread_ = -1;
}

void MPRRT::getPlannerData(ob::PlannerData &data) const
{
    Replanner::getPlannerData(data);
    if (kept_.planner)
        kept_.planner->getPlannerData(data);
    addReplanCount(data);
    data.properties["threads INTEGER"] = std::to_string(reports_.size());
    data.properties["best thread INTEGER"] = std::to_string(bestThread_);
    std::size_t iterations = 0;
    for (std::size_t i = 0; i < reports_.size(); ++i)
    {
        const ThreadReport &report = reports_[i];
        const std::string prefix = "thread " + std::to_string(i) + " ";
        data.properties[prefix + "best length REAL"] = exactString(report.bestLength);
        data.properties[prefix + "runs INTEGER"] = std::to_string(report.runs);
        data.properties[prefix + "iterations INTEGER"] = std::to_string(report.iterations);
        iterations += report.iterations;
    }
    data.properties["iterations INTEGER"] = std::to_string(iterations);
}
}  // namespace ompl_replan::planners
