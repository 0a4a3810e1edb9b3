// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// A fresh folder under /tmp for a test's files, removed with them at the end of the test.
#ifndef OMPL_REPLAN_TESTS_TOOLS_TEMP_DIR_
#define OMPL_REPLAN_TESTS_TOOLS_TEMP_DIR_

#include <stdlib.h>

#include <cstdlib>
#include <string>

namespace ompl_replan::test
{
/** A fresh folder under /tmp, removed with its files at the end of the test. */
class TempDir
{
public:
    TempDir()
    {
        std::string pattern = "/tmp/ompl_replan_test_results_XXXXXX";
        if (mkdtemp(pattern.data()) != nullptr)
            path_ = pattern;
    }
    ~TempDir()
    {
        if (!path_.empty())
            std::system(("rm -rf '" + path_ + "'").c_str());
    }
    TempDir(const TempDir &) = delete;
    TempDir &operator=(const TempDir &) = delete;
    const std::string &path() const
    {
        return path_;
    }

private:
    std::string path_;
};
}  // namespace ompl_replan::test

#endif
