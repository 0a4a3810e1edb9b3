// SPDX-License-Identifier: BSD-3-Clause
// DeferredRemovalNearestNeighbors against a brute-force oracle: the same live elements and neighbours (equidistant ones
// by key) whatever the removals and rebuilds in between, every removed element released exactly once, and only when
// no structure holds it any more.
#include "ompl_replan/planners/DeferredRemovalNearestNeighbors.h"

#include <gtest/gtest.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <set>
#include <vector>

namespace
{
using ompl_replan::planners::DeferredRemovalNearestNeighbors;

struct Point
{
    std::array<double, 3> x{};
    std::uint64_t id{0};  // the key: the order of creation
    bool released{false};  // the structure let go of it
    bool removed{false};
};

double distance(const Point *a, const Point *b)
{
    double sum = 0.0;
    for (std::size_t i = 0; i < 3; ++i)
        sum += (a->x[i] - b->x[i]) * (a->x[i] - b->x[i]);
    return std::sqrt(sum);
}

class DeferredRemovalTest : public ::testing::Test
{
protected:
    DeferredRemovalTest()
      : nn_([] { return new ompl::NearestNeighborsGNATNoThreadSafety<Point *>(); },
            [this](Point *const &p)
            {
                // Released once, only after it was removed, and never queried again (checked by distance()).
                ASSERT_TRUE(p->removed);
                ASSERT_FALSE(p->released);
                p->released = true;
                ++releases_;
                releasedIds_.push_back(p->id);
            },
            [](Point *const &p) { return p->id; })
    {
        nn_.setDistanceFunction(
            [](Point *const &a, Point *const &b)
            {
                EXPECT_FALSE(a->released || b->released) << "a released element was used";
                return distance(a, b);
            });
    }

    Point *make()
    {
        points_.push_back(std::make_unique<Point>());
        points_.back()->id = points_.size();
        for (double &c : points_.back()->x)
            c = rng_.uniform01();
        return points_.back().get();
    }

    /** A point at one of \e sites random places: many elements at the same distance from any query. */
    Point *makeOnSite(std::size_t sites)
    {
        Point *p = make();
        const auto site = static_cast<double>(rng_.uniformInt(0, static_cast<int>(sites) - 1));
        p->x = {site / static_cast<double>(sites), 0.5, 0.25};
        return p;
    }

    void add(Point *p)
    {
        nn_.add(p);
        live_.insert(p);
    }

    void remove(Point *p)
    {
        p->removed = true;
        EXPECT_TRUE(nn_.remove(p));
        live_.erase(p);
    }

    /** One round of a repaired tree: 100 elements from \e make added (and kept in \e order), then a random subset
        of at most 80 of all those still there removed, as a repair loses a subtree. */
    template <typename Make>
    void growAndPrune(std::vector<Point *> &order, const Make &make)
    {
        for (int i = 0; i < 100; ++i)
        {
            Point *p = make();
            add(p);
            order.push_back(p);
        }
        std::size_t removed = 0;
        for (Point *p : order)
            if (!p->removed && rng_.uniform01() < 0.4 && removed++ < 80)
                remove(p);
    }

    /** The k nearest live elements, by brute force; equidistant ones by key. */
    std::vector<Point *> bruteK(const Point *q, std::size_t k) const
    {
        std::vector<Point *> all(live_.begin(), live_.end());
        std::sort(all.begin(), all.end(),
                  [q](const Point *a, const Point *b)
                  { return distance(q, a) < distance(q, b) || (distance(q, a) == distance(q, b) && a->id < b->id); });
        all.resize(std::min(k, all.size()));
        return all;
    }

    void expectSameAsBruteForce()
    {
        ASSERT_EQ(nn_.size(), live_.size());
        std::vector<Point *> listed;
        nn_.list(listed);
        EXPECT_EQ(std::set<Point *>(listed.begin(), listed.end()), live_);
        Point *q = make();
        for (std::size_t k : {1u, 7u, 40u})
        {
            std::vector<Point *> found;
            nn_.nearestK(q, k, found);
            const auto expected = bruteK(q, k);
            ASSERT_EQ(found.size(), expected.size()) << "k = " << k;
            for (std::size_t i = 0; i < found.size(); ++i)
                EXPECT_EQ(found[i]->id, expected[i]->id) << "k = " << k << ", i = " << i;
        }
        if (!live_.empty())
        {
            EXPECT_DOUBLE_EQ(distance(q, nn_.nearest(q)), distance(q, bruteK(q, 1).front()));
        }
        std::vector<Point *> within;
        nn_.nearestR(q, 0.3, within);
        std::vector<Point *> expectedWithin = bruteK(q, live_.size());
        expectedWithin.erase(std::remove_if(expectedWithin.begin(), expectedWithin.end(),
                                            [q](const Point *p) { return distance(q, p) > 0.3; }),
                             expectedWithin.end());
        EXPECT_EQ(within, expectedWithin);
    }

    ompl::RNG rng_{42};
    std::vector<std::unique_ptr<Point>> points_;
    std::set<Point *> live_;
    std::size_t releases_{0};
    std::vector<std::uint64_t> releasedIds_;
    DeferredRemovalNearestNeighbors<Point *> nn_;
};

TEST_F(DeferredRemovalTest, QueriesSkipRemovedElementsThroughRebuilds)
{
    std::vector<Point *> order;
    bool sawRebuild = false;
    for (int round = 0; round < 40; ++round)
    {
        growAndPrune(order, [this] { return make(); });
        sawRebuild = sawRebuild || nn_.rebuilding();
        expectSameAsBruteForce();
        if (HasFatalFailure())
            return;
    }
    EXPECT_TRUE(sawRebuild) << "the test never exercised a rebuild";
    EXPECT_GT(releases_, 0u) << "no rebuild completed";
    const auto removed = static_cast<std::size_t>(
        std::count_if(points_.begin(), points_.end(), [](const auto &p) { return p->removed; }));
    EXPECT_EQ(releases_ + nn_.removedCount(), removed);
}

// Many elements share a place, so that queries meet many at the same distance: those come by key (GNAT orders them
// by the addresses of its storage), and nearestK() keeps the ones of lowest key at the k-th distance.
TEST_F(DeferredRemovalTest, EquidistantElementsComeByKey)
{
    std::vector<Point *> order;
    for (int round = 0; round < 30; ++round)
    {
        growAndPrune(order, [this] { return makeOnSite(12); });
        expectSameAsBruteForce();
        for (int i = 0; i < 3 && !HasFatalFailure(); ++i)
        {
            // A query on a site: the equidistant elements are its own.
            Point *q = makeOnSite(12);
            std::vector<Point *> found;
            nn_.nearestK(q, 5, found);
            EXPECT_EQ(found, bruteK(q, 5));
        }
        if (HasFatalFailure())
            return;
    }
    EXPECT_GT(releases_, 0u) << "no rebuild completed";
}

// Removed elements are released in the order of removal, not in that of a hash of their addresses.
TEST_F(DeferredRemovalTest, ClearReleasesInTheOrderOfRemoval)
{
    std::vector<Point *> added;
    for (int i = 0; i < 300; ++i)
    {
        added.push_back(make());
        add(added.back());
    }
    std::vector<std::uint64_t> removedIds;
    for (std::size_t i = 0; i < 60; ++i)
    {
        Point *p = added[(i * 37) % added.size()];
        remove(p);
        removedIds.push_back(p->id);
    }
    ASSERT_FALSE(nn_.rebuilding());
    nn_.clear();
    EXPECT_EQ(releasedIds_, removedIds);
}

TEST_F(DeferredRemovalTest, RemovalAloneNeverRebuilds)
{
    for (int i = 0; i < 2000; ++i)
        add(make());
    std::vector<Point *> all(live_.begin(), live_.end());
    for (std::size_t i = 0; i < all.size(); i += 2)
        remove(all[i]);
    EXPECT_TRUE(nn_.rebuilding());  // started, but only add() advances it
    EXPECT_EQ(releases_, 0u);
    expectSameAsBruteForce();
    for (int i = 0; i < 400; ++i)
        add(make());  // 16 copies per add: the 1000 survivors are copied within 63 adds
    EXPECT_FALSE(nn_.rebuilding());
    EXPECT_EQ(releases_, 1000u);
    expectSameAsBruteForce();
}

// A cluster of removed elements, few in all: a query there wades through them (crowded()), and rebuildStep(),
// which a planner calls between evaluations of its termination condition, rebuilds without any add().
TEST_F(DeferredRemovalTest, CrowdedQueriesAndRebuildSteps)
{
    for (int i = 0; i < 2000; ++i)
        add(make());
    // Every element within 0.2 of the centre goes: about 3 % of them, far below a quarter.
    Point centre;
    centre.x = {0.5, 0.5, 0.5};
    std::vector<Point *> all(live_.begin(), live_.end());
    std::size_t removed = 0;
    for (Point *p : all)
        if (distance(p, &centre) < 0.2)
        {
            remove(p);
            ++removed;
        }
    ASSERT_GT(removed, 64u);
    EXPECT_FALSE(nn_.rebuilding());
    EXPECT_FALSE(nn_.crowded());
    EXPECT_FALSE(nn_.rebuildStep(100)) << "nothing asks for a rebuild yet";

    std::vector<Point *> found;
    nn_.nearestK(&centre, 1, found);
    EXPECT_TRUE(nn_.crowded()) << "the nearest live element lies behind the removed ones";
    ASSERT_TRUE(nn_.rebuildStep(100));  // begins the rebuild, copies 100
    EXPECT_FALSE(nn_.crowded());
    expectSameAsBruteForce();
    std::size_t steps = 1;
    while (nn_.rebuildStep(100))
        ++steps;
    const std::size_t live = 2000 - removed;
    EXPECT_GE(steps, live / 100 - 1);  // 100 copies a step
    EXPECT_LE(steps, live / 100 + 1);
    EXPECT_EQ(releases_, removed);
    EXPECT_EQ(nn_.removedCount(), 0u);
    nn_.nearestK(&centre, 1, found);
    EXPECT_FALSE(nn_.crowded());
    expectSameAsBruteForce();
}

TEST_F(DeferredRemovalTest, RemovingTwiceIsRefusedAndClearReleasesEverything)
{
    std::vector<Point *> added;
    for (int i = 0; i < 300; ++i)
    {
        added.push_back(make());
        add(added.back());
    }
    remove(added[0]);
    EXPECT_FALSE(nn_.remove(added[0]));
    for (std::size_t i = 1; i < 150; ++i)
        remove(added[i]);
    nn_.clear();
    EXPECT_EQ(releases_, 150u);
    EXPECT_EQ(nn_.size(), 0u);
    live_.clear();
    expectSameAsBruteForce();
}
}  // namespace
