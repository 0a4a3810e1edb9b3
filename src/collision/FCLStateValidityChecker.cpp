// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/collision/FCLStateValidityChecker.h"

#include "CheckerCore.h"
#include "ompl_replan/Exception.h"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <atomic>

namespace ob = ompl::base;

namespace ompl_replan::collision
{
namespace
{
const double *values(const ob::State *state)
{
    return state->as<ob::RealVectorStateSpace::StateType>()->values;
}

SceneSnapshotPtr orEmpty(SceneSnapshotPtr snapshot)
{
    return snapshot ? std::move(snapshot) : SceneSnapshot::empty();
}
}  // namespace

FCLStateValidityChecker::FCLStateValidityChecker(const ob::SpaceInformationPtr &si, robot::RobotModelConstPtr model,
                                                 SceneSnapshotPtr snapshot, const CheckerOptions &options)
  : ob::StateValidityChecker(si)
  , core_(std::make_unique<detail::CheckerCore>(std::move(model), si ? si->getStateSpace() : nullptr, options))
  , snapshot_(orEmpty(std::move(snapshot)))
{
    specs_.clearanceComputationType = options.clearance;
}

FCLStateValidityChecker::~FCLStateValidityChecker() = default;

void FCLStateValidityChecker::setSnapshot(SceneSnapshotPtr snapshot)
{
    std::atomic_store(&snapshot_, orEmpty(std::move(snapshot)));
}

SceneSnapshotPtr FCLStateValidityChecker::getSnapshot() const
{
    return std::atomic_load(&snapshot_);
}

void FCLStateValidityChecker::setCheckBudget(std::size_t checks)
{
    checkBudget_.store(checks, std::memory_order_relaxed);
    checkCount_.store(0, std::memory_order_relaxed);
    refusedChecks_.store(0, std::memory_order_relaxed);
    overrunTaken_.store(false, std::memory_order_relaxed);
}

void FCLStateValidityChecker::setCheckDeadline(std::chrono::steady_clock::time_point deadline)
{
    checkDeadline_.store(deadline.time_since_epoch().count(), std::memory_order_relaxed);
}

void FCLStateValidityChecker::resetCheckCount()
{
    setCheckBudget(std::numeric_limits<std::size_t>::max());
    checkDeadline_.store(std::numeric_limits<std::int64_t>::max(), std::memory_order_relaxed);
}

std::size_t FCLStateValidityChecker::getCheckCount() const
{
    return checkCount_.load(std::memory_order_relaxed);
}

std::size_t FCLStateValidityChecker::getRefusedCheckCount() const
{
    return refusedChecks_.load(std::memory_order_relaxed);
}

bool FCLStateValidityChecker::checkBudgetSpent() const
{
    return checkCount_.load(std::memory_order_relaxed) >= checkBudget_.load(std::memory_order_relaxed) ||
           checkDeadlinePassed();
}

bool FCLStateValidityChecker::checkDeadlinePassed() const
{
    const std::int64_t deadline = checkDeadline_.load(std::memory_order_relaxed);
    return deadline != std::numeric_limits<std::int64_t>::max() &&
           std::chrono::steady_clock::now().time_since_epoch().count() >= deadline;
}

bool FCLStateValidityChecker::takeCheck() const
{
    // A compare-and-swap rather than a read and an add: two threads that read the last check of the budget at once
    // must not both take it.
    const std::size_t budget = checkBudget_.load(std::memory_order_relaxed);
    std::size_t count = checkCount_.load(std::memory_order_relaxed);
    while (count < budget)
        if (checkCount_.compare_exchange_weak(count, count + 1, std::memory_order_relaxed))
            return true;
    return false;
}

bool FCLStateValidityChecker::admitCheck() const
{
    if (!checkDeadlinePassed() && takeCheck())
        return true;
    refusedChecks_.fetch_add(1, std::memory_order_relaxed);
    return false;
}

bool FCLStateValidityChecker::stopAtDeadline() const
{
    if (!checkDeadlinePassed())
        return false;
    refusedChecks_.fetch_add(1, std::memory_order_relaxed);
    return true;
}

FCLStateValidityChecker::MotionCount::MotionCount(const FCLStateValidityChecker &checker)
  : checker_(checker), admitted_(checker.admitCheck())
{
    taken_ = admitted_ ? 1 : 0;
}

bool FCLStateValidityChecker::MotionCount::nextState()
{
    if (used_ < taken_)
    {
        ++used_;
        return true;
    }
    // A motion that began within the budget may go past it, if no other motion check has: so the count stays below
    // the budget plus one motion's states however many threads check at once, and one thread's motions end as they
    // would without a budget.
    if (!checker_.takeCheck())
    {
        if (!overrun_ && checker_.overrunTaken_.exchange(true, std::memory_order_relaxed))
        {
            checker_.refusedChecks_.fetch_add(1, std::memory_order_relaxed);
            return false;
        }
        overrun_ = true;
        checker_.checkCount_.fetch_add(1, std::memory_order_relaxed);
    }
    ++taken_;
    ++used_;
    return true;
}

void FCLStateValidityChecker::MotionCount::settle(std::size_t posed)
{
    if (posed >= taken_)
    {
        checker_.checkCount_.fetch_add(posed - taken_, std::memory_order_relaxed);
        return;
    }
    // Give back what was taken and not posed, never below zero (a reset may have come between).
    const std::size_t back = taken_ - posed;
    std::size_t count = checker_.checkCount_.load(std::memory_order_relaxed);
    while (
        !checker_.checkCount_.compare_exchange_weak(count, count >= back ? count - back : 0, std::memory_order_relaxed))
    {
    }
}

bool FCLStateValidityChecker::isValid(const ob::State *state) const
{
    if (!admitCheck())
        return false;
    const SceneSnapshotPtr snapshot = std::atomic_load(&snapshot_);
    return isValid(values(state), *snapshot);
}

bool FCLStateValidityChecker::isValid(const ob::State *state, double &dist) const
{
    dist = 0.0;
    if (!admitCheck())
        return false;
    const SceneSnapshotPtr snapshot = std::atomic_load(&snapshot_);
    const double *q = values(state);
    detail::CheckerCore::Lease c(*core_);
    const bool valid = core_->isValid(q, *c, snapshot->getData());
    // isValid() left the link poses of q in the context; the element poses (which the sphere filter skips) and the
    // distance remain to do.
    if (valid)
    {
        core_->poseElements(*c);
        dist = core_->sceneDistance(*c, snapshot->getData());
    }
    return valid;
}

double FCLStateValidityChecker::clearance(const ob::State *state) const
{
    if (!admitCheck())
        return 0.0;
    const SceneSnapshotPtr snapshot = std::atomic_load(&snapshot_);
    return clearance(values(state), *snapshot);
}

bool FCLStateValidityChecker::isValid(const ob::State *state, const SceneSnapshot &snapshot) const
{
    return isValid(values(state), snapshot);
}

bool FCLStateValidityChecker::isValid(const double *q, const SceneSnapshot &snapshot) const
{
    detail::CheckerCore::Lease c(*core_);
    return core_->isValid(q, *c, snapshot.getData());
}

namespace
{
void checkSize(const Eigen::Ref<const Eigen::VectorXd> &q, const detail::CheckerCore &core, const char *what)
{
    if (q.size() != static_cast<Eigen::Index>(core.dimension()))
        throw Exception(std::string("FCLStateValidityChecker::") + what + ": configuration of size " +
                        std::to_string(q.size()) + " for robot '" + core.model()->getName() + "' with " +
                        std::to_string(core.dimension()) + " planning joints");
}
}  // namespace

bool FCLStateValidityChecker::isValid(const Eigen::Ref<const Eigen::VectorXd> &q) const
{
    checkSize(q, *core_, "isValid");
    if (!admitCheck())
        return false;
    const SceneSnapshotPtr snapshot = std::atomic_load(&snapshot_);
    return isValid(q.data(), *snapshot);
}

bool FCLStateValidityChecker::isValid(const Eigen::Ref<const Eigen::VectorXd> &q, const SceneSnapshot &snapshot) const
{
    checkSize(q, *core_, "isValid");
    return isValid(q.data(), snapshot);
}

double FCLStateValidityChecker::clearance(const double *q, const SceneSnapshot &snapshot) const
{
    detail::CheckerCore::Lease c(*core_);
    core_->computePoses(q, *c);
    return core_->sceneDistance(*c, snapshot.getData());
}

double FCLStateValidityChecker::clearance(const Eigen::Ref<const Eigen::VectorXd> &q) const
{
    checkSize(q, *core_, "clearance");
    if (!admitCheck())
        return 0.0;
    const SceneSnapshotPtr snapshot = std::atomic_load(&snapshot_);
    return clearance(q.data(), *snapshot);
}

double FCLStateValidityChecker::clearance(const Eigen::Ref<const Eigen::VectorXd> &q,
                                          const SceneSnapshot &snapshot) const
{
    checkSize(q, *core_, "clearance");
    return clearance(q.data(), snapshot);
}

CollisionReport FCLStateValidityChecker::check(const Eigen::Ref<const Eigen::VectorXd> &q,
                                               const SceneSnapshot &snapshot) const
{
    checkSize(q, *core_, "check");
    CollisionReport report;
    detail::CheckerCore::Lease c(*core_);
    report.withinBounds = core_->inBounds(q.data());
    core_->computePoses(q.data(), *c);
    core_->collectContacts(*c, snapshot.getData(), report);
    return report;
}

const robot::RobotModelConstPtr &FCLStateValidityChecker::getRobotModel() const
{
    return core_->model();
}

const CheckerOptions &FCLStateValidityChecker::getOptions() const
{
    return core_->options();
}

const std::vector<std::pair<int, int>> &FCLStateValidityChecker::getSelfCollisionPairs() const
{
    return core_->selfLinkPairs();
}

const std::vector<std::pair<int, int>> &FCLStateValidityChecker::getReferenceContactPairs() const
{
    return core_->referenceContactPairs();
}

namespace
{
/** Obstacle \e index of \e snapshot, for the per-link queries named \e what; throws naming it when out of range. */
const detail::ObstacleEntry &entryAt(const SceneSnapshot &snapshot, std::size_t index, const char *what)
{
    const auto &entries = snapshot.getData().entries;
    if (index >= entries.size())
        throw Exception(std::string("FCLStateValidityChecker::") + what + ": obstacle index " + std::to_string(index) +
                        " out of range (the snapshot has " + std::to_string(entries.size()) + " obstacles)");
    return *entries[index];
}
}  // namespace

void FCLStateValidityChecker::linkClearances(const Eigen::Ref<const Eigen::VectorXd> &q, const SceneSnapshot &snapshot,
                                             std::size_t obstacle, double cap, std::vector<double> &out) const
{
    checkSize(q, *core_, "linkClearances");
    const detail::ObstacleEntry &entry = entryAt(snapshot, obstacle, "linkClearances");
    out.assign(core_->linkRadii().size(), cap);
    detail::CheckerCore::Lease c(*core_);
    core_->computePoses(q.data(), *c);
    for (std::size_t e = 0; e < core_->elements().size(); ++e)
    {
        const int link = core_->elements()[e].link;
        const double d = core_->elementEntryDistance(static_cast<int>(e), entry, *c, out[link]);
        out[link] = std::max(0.0, std::min(out[link], d));
    }
}

void FCLStateValidityChecker::linkProximities(const Eigen::Ref<const Eigen::VectorXd> &q, const SceneSnapshot &snapshot,
                                              std::size_t obstacle, double cap, std::vector<LinkProximity> &out) const
{
    checkSize(q, *core_, "linkProximities");
    const detail::ObstacleEntry &entry = entryAt(snapshot, obstacle, "linkProximities");
    out.resize(core_->elements().size());
    detail::CheckerCore::Lease c(*core_);
    core_->computePoses(q.data(), *c);
    for (std::size_t e = 0; e < out.size(); ++e)
        core_->elementEntryProximity(static_cast<int>(e), entry, *c, cap, out[e]);
}

const std::vector<double> &FCLStateValidityChecker::getLinkRadii() const
{
    return core_->linkRadii();
}
}  // namespace ompl_replan::collision
