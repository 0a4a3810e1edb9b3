// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_PLANNERS_MARS_GRAPH_
#define OMPL_REPLAN_PLANNERS_MARS_GRAPH_

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace ompl_replan::planners::mars
{
/** \brief The scene a validity check was made on: the snapshot revision of a replan() request, or one solve()
    call (the scene of a solve() has no revision, so its checks are never trusted by another call). */
struct CheckKey
{
    std::uint64_t value{0};
    bool isRevision{false};

    bool operator==(const CheckKey &other) const
    {
        return value == other.value && isRevision == other.isRevision;
    }
    bool operator!=(const CheckKey &other) const
    {
        return !(*this == other);
    }
};

/** \brief What is known of a node or an edge on the scene of its CheckKey. */
enum class Validity : std::uint8_t
{
    UNKNOWN,
    VALID,
    INVALID
};

/** \brief Outcome of checking a route lazily. */
enum class RouteCheck
{
    /** Every node and edge of the route was checked in this call and is valid. */
    VALID,
    /** A node or edge was found invalid (and marked so); search again. */
    INVALID,
    /** The termination condition became true before the route was fully checked. */
    INTERRUPTED
};

/** \brief The graph of MARS (Net in the reference implementation): the waypoints of the current path, of the
    alternative paths and of every connecting path found so far, joined by undirected edges that cache their
    length and what is known of their validity.

    Validity is lazy and scene-aware. A call (one solve() or replan()) has a number and a CheckKey. Within the
    call, what the call itself checked is trusted. Across calls, only "invalid on the same scene" is trusted
    (it is conservative); everything else is optimistic: an edge counts as its length until a route through it
    is about to be used, and is then checked with the SpaceInformation (si->isValid(), si->checkMotion()). So a
    route reported VALID by checkRoute() has had every node and edge checked during the current call. */
class Graph
{
public:
    using Id = std::size_t;
    static constexpr Id NONE = std::numeric_limits<Id>::max();

    struct Node
    {
        /** The waypoint (owned by the graph). */
        ompl::base::State *state{nullptr};
        /** Incident edges (ids). */
        std::vector<Id> edges;
        /** The state satisfies the goal. */
        bool goal{false};
        /** The node lies on the initial path or on an alternative path (never pruned). */
        bool onPath{false};
        /** The call that created the node. */
        std::uint64_t created{0};
        /** The last call that used the node (searched through it, connected to it, returned it). */
        std::uint64_t used{0};
        /** The last call whose current path held the node. */
        std::uint64_t seen{0};
        Validity validity{Validity::UNKNOWN};
        CheckKey checkedOn;
        std::uint64_t checkedIn{0};
        bool alive{false};
    };

    struct Edge
    {
        Id a{NONE};
        Id b{NONE};
        double length{0.0};
        Validity validity{Validity::UNKNOWN};
        CheckKey checkedOn;
        std::uint64_t checkedIn{0};
        bool alive{false};

        Id other(Id n) const
        {
            return n == a ? b : a;
        }
    };

    explicit Graph(ompl::base::SpaceInformationPtr si);
    ~Graph();

    Graph(const Graph &) = delete;
    Graph &operator=(const Graph &) = delete;

    /** \brief Frees every node and edge. */
    void clear();

    /** \brief The call whose checks are trusted, and the scene it checks on. */
    void beginCall(std::uint64_t call, const CheckKey &key);
    std::uint64_t currentCall() const
    {
        return call_;
    }
    const CheckKey &currentKey() const
    {
        return key_;
    }

    /** \brief A new node holding a copy of \e state. */
    Id addNode(const ompl::base::State *state);
    /** \brief Removes a node and its edges. */
    void removeNode(Id id);
    /** \brief The node within \e tolerance of \e state (the nearest), or NONE. */
    Id findNode(const ompl::base::State *state, double tolerance) const;

    /** \brief The edge between \e a and \e b, added (with its length and unknown validity) when missing. */
    Id addEdge(Id a, Id b);
    /** \brief The edge between \e a and \e b, or NONE. */
    Id findEdge(Id a, Id b) const;

    Node &node(Id id)
    {
        return nodes_[id];
    }
    const Node &node(Id id) const
    {
        return nodes_[id];
    }
    Edge &edge(Id id)
    {
        return edges_[id];
    }
    const Edge &edge(Id id) const
    {
        return edges_[id];
    }
    /** \brief Ids run from 0 to these bounds; removed ones are not alive. */
    std::size_t nodeSlots() const
    {
        return nodes_.size();
    }
    std::size_t edgeSlots() const
    {
        return edges_.size();
    }
    std::size_t numNodes() const
    {
        return numNodes_;
    }
    std::size_t numEdges() const
    {
        return numEdges_;
    }
    /** \brief Bumped whenever a search could give another answer (edges added or removed, validity found). */
    std::uint64_t version() const
    {
        return version_;
    }

    /** \brief Makes \e id a goal node (searches end at goal nodes). */
    void markGoal(Id id);

    /** \brief Records what the current call learnt (or was told) about an edge or a node. */
    void setEdgeValidity(Id id, Validity validity);
    void setNodeValidity(Id id, Validity validity);
    /** \brief Forgets what is known of an edge (its cost becomes optimistic again). */
    void resetEdgeValidity(Id id);

    /** \brief Checked valid in the current call. */
    bool edgeVerified(Id id) const;
    bool nodeVerified(Id id) const;
    /** \brief Known invalid on the current scene. */
    bool edgeBlocked(Id id) const;
    bool nodeBlocked(Id id) const;
    /** \brief The cost a search gives an edge: infinity when it or an end is known invalid, else its length. */
    double optimisticCost(Id id) const;

    /** \brief Checks \e id with si->isValid() unless the current call knows it already; true when valid. An
        invalid answer given once \e ptc is true is not recorded: the checker may have refused the check at the end
        of the call's budget. */
    bool checkNode(Id id, const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Optimistic cost-to-go to the nearest goal node, for every node (Dijkstra from the goal nodes over
        optimisticCost()); \e next[n] is the neighbour on that route (NONE at goals and unreachable nodes). */
    void costToGo(std::vector<double> &cost, std::vector<Id> &next) const;

    /** \brief Checks the nodes and edges of \e route (in order) that the current call has not checked; the
        first invalid one is marked (not one answered invalid once \e ptc is true: INTERRUPTED then). \e checks
        counts the motion and state checks made. */
    RouteCheck checkRoute(const std::vector<Id> &route, const ompl::base::PlannerTerminationCondition &ptc,
                          std::size_t &checks);

    /** \brief Sum of the edge lengths along \e route (infinity when two consecutive nodes have no edge). */
    double routeLength(const std::vector<Id> &route) const;

private:
    ompl::base::SpaceInformationPtr si_;
    std::vector<Node> nodes_;
    std::vector<Edge> edges_;
    std::vector<Id> freeNodes_;
    std::vector<Id> freeEdges_;
    std::size_t numNodes_{0};
    std::size_t numEdges_{0};
    std::uint64_t version_{0};
    std::uint64_t call_{0};
    CheckKey key_;
};
}  // namespace ompl_replan::planners::mars

#endif
