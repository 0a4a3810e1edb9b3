// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/Exception.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <unordered_set>
#include <utility>
#include <vector>

namespace ompl_replan::planners
{
/**
 * \brief A nearest-neighbour structure for trees that lose nodes while a planner's time runs: removal costs O(1) and
 * never rebuilds anything at once.
 *
 * OMPL's GNAT rebuilds itself whenever a pivot is removed, and every 500 removals; a rebuild of 28000 states takes
 * about 15 ms and cannot be interrupted, and a DRRT* tree that lost 1300 such nodes spent hundreds of milliseconds
 * past its budget in them. Here a removed element is only marked (queries skip it). Once the marked elements are a
 * quarter of the structure, a new structure is filled with the live elements a few at a time, \c step insertions
 * within each later add(), and replaces the old one when it is complete: removing a whole subtree stays O(1) per node.
 *
 * A removed element stays in use by the structure (its distance can still be computed) until it is handed to the
 * release function, which is where its owner frees it; clear() and the destructor release every removed element.
 * Releases come in an order set by the calls alone (the order of removal, or of the rebuild), never by addresses:
 * the order of the frees decides where later elements land. remove() must be given an element that is in the
 * structure.
 *
 * Given a key (a number per element, unique among the elements held), queries return equidistant elements by
 * increasing key, and nearestK() keeps those of lowest key at the k-th distance: GNAT orders them by the addresses of
 * its own storage, so that otherwise the answers, and the choices of a planner, change with the heap layout.
 */
template <typename T>
class DeferredRemovalNearestNeighbors : public ompl::NearestNeighbors<T>
{
public:
    using DistanceFunction = typename ompl::NearestNeighbors<T>::DistanceFunction;
    /** Makes an empty structure (the one that holds the elements; GNAT for metric spaces, as in OMPL). */
    using Allocator = std::function<ompl::NearestNeighbors<T> *()>;
    /** Called once for every removed element that no structure refers to any more. */
    using Release = std::function<void(const T &)>;
    /** The order of equidistant elements (see above). */
    using Key = std::function<std::uint64_t(const T &)>;

    DeferredRemovalNearestNeighbors(Allocator allocate, Release release, Key key = Key(),
                                    std::size_t step = DEFAULT_STEP)
      : allocate_(std::move(allocate)), release_(std::move(release)), key_(std::move(key)),
        step_(std::max<std::size_t>(step, 1)), active_(allocate_())
    {
    }

    ~DeferredRemovalNearestNeighbors() override
    {
        releaseRemoved();
    }

    DeferredRemovalNearestNeighbors(const DeferredRemovalNearestNeighbors &) = delete;
    DeferredRemovalNearestNeighbors &operator=(const DeferredRemovalNearestNeighbors &) = delete;

    void setDistanceFunction(const DistanceFunction &distFun) override
    {
        ompl::NearestNeighbors<T>::setDistanceFunction(distFun);
        active_->setDistanceFunction(distFun);
        if (next_)
            next_->setDistanceFunction(distFun);
    }

    bool reportsSortedResults() const override
    {
        return active_->reportsSortedResults();
    }

    void clear() override
    {
        active_->clear();
        next_.reset();
        pending_.clear();
        pendingNext_ = 0;
        crowded_ = false;
        releaseRemoved();
    }

    void add(const T &data) override
    {
        active_->add(data);
        if (next_)
            next_->add(data);
        advance(step_);
    }

    void add(const std::vector<T> &data) override
    {
        active_->add(data);
        if (next_)
            next_->add(data);
        advance(step_);
    }

    bool remove(const T &data) override
    {
        if (isRemoved(data))
            return false;
        removed_.insert(data);
        removedOrder_.push_back(data);
        if (!next_ && removed_.size() >= MIN_REBUILD &&
            static_cast<double>(removed_.size()) >= REBUILD_FRACTION * static_cast<double>(active_->size()))
            startRebuild();
        return true;
    }

    // GNAT's nearest element is the first of the equidistant ones in its traversal (strict comparisons), which
    // depends on the order of insertion, not on addresses.
    T nearest(const T &data) const override
    {
        if (size() == 0)
            throw ompl::Exception("No elements found in nearest neighbors data structure");
        T found = active_->nearest(data);
        if (!isRemoved(found))
            return found;
        std::vector<T> one;
        nearestK(data, 1, one);
        return one.front();
    }

    void nearestK(const T &data, std::size_t k, std::vector<T> &nbh) const override
    {
        nbh.clear();
        if (k == 0)
            return;
        // Asks for more neighbours until k of them are live (or there are no more); with a key, until one more is
        // and it is farther than the k-th, so that every element at the k-th distance is there to choose from by key.
        const std::size_t wanted = key_ ? k + 1 : k;
        std::size_t request = wanted;
        while (true)
        {
            active_->nearestK(data, request, nbh);
            const std::size_t found = nbh.size();
            dropRemoved(nbh);
            orderTies(data, nbh);
            if (found < request || (nbh.size() >= wanted && (!key_ || distances_[k] > distances_[k - 1])))
            {
                noteDropped(found - nbh.size(), wanted);
                break;
            }
            request = std::max(request * 2, request + (found - nbh.size()));
        }
        if (nbh.size() > k)
            nbh.resize(k);
    }

    void nearestR(const T &data, double radius, std::vector<T> &nbh) const override
    {
        active_->nearestR(data, radius, nbh);
        const std::size_t found = nbh.size();
        dropRemoved(nbh);
        noteDropped(found - nbh.size(), nbh.size());
        orderTies(data, nbh);
    }

    std::size_t size() const override
    {
        // active_ holds every element ever added and not released, removed or not.
        return active_->size() - removed_.size() - carried_.size();
    }

    void list(std::vector<T> &data) const override
    {
        active_->list(data);
        dropRemoved(data);
    }

    /** Elements removed but still held (and not yet released). */
    std::size_t removedCount() const
    {
        return removed_.size() + carried_.size();
    }

    /** Whether a rebuild is in progress. */
    bool rebuilding() const
    {
        return next_ != nullptr;
    }

    /** Copies up to \e insertions more elements into the structure being rebuilt (the new one replaces the old one
        when it is complete); returns whether a rebuild is still in progress. A planner that removes many elements
        calls it between evaluations of its termination condition: until the rebuild is complete, every query also
        wades through the removed elements (when they outnumber the live ones, a k-nearest query asks for several
        times k), and add() alone copies only a few elements at a time. */
    bool rebuildStep(std::size_t insertions)
    {
        if (!next_ && crowded_ && removed_.size() >= MIN_REBUILD)
            startRebuild();
        crowded_ = false;
        advance(insertions);
        return rebuilding();
    }

    /** Whether a query has waded through more removed elements than it returned (they crowd a region of the space, a
        subtree that went, however few they are in all) since the last rebuild began; rebuildStep() then begins
        one. */
    bool crowded() const
    {
        return crowded_;
    }

private:
    static constexpr std::size_t DEFAULT_STEP = 16;
    static constexpr std::size_t MIN_REBUILD = 64;
    static constexpr double REBUILD_FRACTION = 0.25;

    bool isRemoved(const T &data) const
    {
        return (!removed_.empty() && removed_.count(data) != 0) || (!carried_.empty() && carried_.count(data) != 0);
    }

    /** A query dropped \e dropped removed elements and returned \e kept: see crowded(). */
    void noteDropped(std::size_t dropped, std::size_t kept) const
    {
        if (dropped > std::max(kept, MIN_REBUILD))
            crowded_ = true;
    }

    void dropRemoved(std::vector<T> &data) const
    {
        if (removed_.empty() && carried_.empty())
            return;
        data.erase(std::remove_if(data.begin(), data.end(), [this](const T &d) { return isRemoved(d); }), data.end());
    }

    /** With a key: sorts \e nbh, the live answer to a query at \e data, by distance and then key, and leaves the
        distances in distances_. Only equidistant elements (or an unsorted answer) cost more than the distances. */
    void orderTies(const T &data, std::vector<T> &nbh) const
    {
        if (!key_)
            return;
        distances_.resize(nbh.size());
        bool ordered = true;
        for (std::size_t i = 0; i < nbh.size(); ++i)
        {
            distances_[i] = this->distFun_(data, nbh[i]);
            ordered = ordered && (i == 0 || distances_[i - 1] < distances_[i]);
        }
        if (ordered)
            return;
        entries_.clear();
        for (std::size_t i = 0; i < nbh.size(); ++i)
            entries_.push_back({distances_[i], key_(nbh[i]), nbh[i]});
        std::sort(entries_.begin(), entries_.end(), [](const Entry &a, const Entry &b)
                  { return a.distance < b.distance || (a.distance == b.distance && a.key < b.key); });
        for (std::size_t i = 0; i < nbh.size(); ++i)
        {
            distances_[i] = entries_[i].distance;
            nbh[i] = entries_[i].data;
        }
    }

    void startRebuild()
    {
        crowded_ = false;
        next_.reset(allocate_());
        if (this->distFun_)
            next_->setDistanceFunction(this->distFun_);
        active_->list(pending_);
        pendingNext_ = 0;
        // What is removed now is not copied: it goes when the new structure replaces the old one.
        carried_.swap(removed_);
        carriedOrder_.swap(removedOrder_);
        removed_.clear();
        removedOrder_.clear();
    }

    void advance(std::size_t step)
    {
        if (!next_)
            return;
        for (std::size_t done = 0; done < step && pendingNext_ < pending_.size(); ++pendingNext_)
        {
            const T &data = pending_[pendingNext_];
            if (carried_.count(data) != 0)
                continue;
            auto dead = removed_.find(data);
            if (dead != removed_.end())
            {
                // Removed during the rebuild before it was copied: it goes with the old structure (its entry in
                // removedOrder_ goes when the rebuild is complete).
                carried_.insert(data);
                carriedOrder_.push_back(data);
                removed_.erase(dead);
                continue;
            }
            next_->add(data);
            ++done;
        }
        if (pendingNext_ < pending_.size())
            return;
        active_ = std::move(next_);
        pending_.clear();
        pending_.shrink_to_fit();
        pendingNext_ = 0;
        dropCarriedFromRemovedOrder();
        for (const T &data : carriedOrder_)
            release_(data);
        carried_.clear();
        carriedOrder_.clear();
    }

    /** Drops from removedOrder_ the elements that advance() moved on to carried_. */
    void dropCarriedFromRemovedOrder()
    {
        removedOrder_.erase(std::remove_if(removedOrder_.begin(), removedOrder_.end(),
                                           [this](const T &d) { return removed_.count(d) == 0; }),
                            removedOrder_.end());
    }

    // In the order of the vectors: the sets, hashed by address, are for lookups only.
    void releaseRemoved()
    {
        dropCarriedFromRemovedOrder();
        for (const T &data : carriedOrder_)
            release_(data);
        for (const T &data : removedOrder_)
            release_(data);
        removed_.clear();
        removedOrder_.clear();
        carried_.clear();
        carriedOrder_.clear();
    }

    /** An element of an answer with its distance and key, while orderTies() sorts it. */
    struct Entry
    {
        double distance;
        std::uint64_t key;
        T data;
    };

    Allocator allocate_;
    Release release_;
    Key key_;
    std::size_t step_;
    /** The structure queries use: every live element, and the removed ones not released yet. */
    std::unique_ptr<ompl::NearestNeighbors<T>> active_;
    /** The structure being filled, while a rebuild runs: every element added since it began, and part of pending_. */
    std::unique_ptr<ompl::NearestNeighbors<T>> next_;
    /** The elements of active_ when the rebuild began, copied into next_ from pendingNext_ on. */
    std::vector<T> pending_;
    std::size_t pendingNext_{0};
    /** Removed elements that next_ (or active_, when no rebuild runs) may hold; removedOrder_ has them in the order
        of removal (and, while a rebuild runs, those that advance() has moved on to carried_). */
    std::unordered_set<T> removed_;
    std::vector<T> removedOrder_;
    /** Removed elements that only active_ holds: released when next_ replaces it, in the order of carriedOrder_. */
    std::unordered_set<T> carried_;
    std::vector<T> carriedOrder_;
    /** Scratch of orderTies(): the distances of the last answer it ordered, and its entries. */
    mutable std::vector<double> distances_;
    mutable std::vector<Entry> entries_;
    /** See crowded(). */
    mutable bool crowded_{false};
};
}  // namespace ompl_replan::planners
