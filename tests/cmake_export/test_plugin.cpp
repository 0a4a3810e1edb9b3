// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The installed conformance suite on the plugin of this folder: the one line a plugin author writes.
#include <ompl_replan/testing/ReplannerConformance.h>

OMPL_REPLAN_CONFORMANCE(ConsumerFromScratch, ompl_replan::test::fromPlugin(CONSUMER_PLUGIN, "ConsumerFromScratch"),
                        false, 20000);
