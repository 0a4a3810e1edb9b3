// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The conformance suite moved to include/ompl_replan/testing/ReplannerConformance.h (installed, with the scenes in
// ompl_replan::testing). This forward stays until test_DRRT.cpp, test_DRRTstar.cpp and GoalRootedTreeChecks.h
// include "ompl_replan/testing/ReplannerConformance.h"; then delete it.
#include "ompl_replan/testing/ReplannerConformance.h"
