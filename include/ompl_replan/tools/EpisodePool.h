// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_TOOLS_EPISODE_POOL_
#define OMPL_REPLAN_TOOLS_EPISODE_POOL_

#include "ompl_replan/tools/EpisodeResults.h"

#include <cstddef>
#include <functional>
#include <string>

namespace ompl_replan::tools
{
/** \brief \e record as one line to send from a child process to its parent: tab-separated column=text pairs and a
    newline (tabs and newlines inside a text are made spaces). decodeRecord() reads it back. */
std::string encodeRecord(const ResultRecord &record);

/** \brief The record of a line written by encodeRecord() (the newline at its end, if any, dropped with it). */
ResultRecord decodeRecord(const std::string &line);

/** \brief What went wrong with a child process (\e what: "the episode process") that ended with \e status as
    waitpid() gives it (-1: it could not be waited for): "" when it exited with 0, "... was killed by signal 11
    (Segmentation fault)", "... exited with status 3". */
std::string processFailure(const std::string &what, int status);

/** \brief The text a child process sent to its parent, and how it ended (waitpid()'s status; -1 when it could not be
    waited for). */
struct ChildProcessResult
{
    std::string output;
    int status{-1};
};

/** \brief Runs \e work in a forked child process (a copy of this one, taken after stdout and stderr were flushed)
    and waits for it: what it returned, and how the child ended. The child never returns into the caller's code: it
    exits with 0 after sending the text, or with 1 when \e work threw or the text could not be sent. Throws
    ompl_replan::Exception when no pipe or process can be made. */
ChildProcessResult runInChildProcess(const std::function<std::string()> &work);

/** \brief Runs jobs (benchmark episodes) each in a child process of its own, at most maxRunning() at a time: a job
    that crashes (a signal, an abort, runaway memory) takes only its own process down, and each starts from a copy of
    the parent taken before any job ran (OMPL's random generators are seeded once per process).

    The child runs the job's Work and sends its record back over a pipe (encodeRecord()); the parent calls Finished
    with it as each job ends, in the order they end. A job whose process did not exit with 0 or sent no complete
    record (one with every column of resultColumns()) is finished with an empty record and a failure that says what
    happened ("the episode process was killed by signal 9 (Killed)"). */
class EpisodePool
{
public:
    /** Makes job \e job's record, in the child process. An exception ends the child with status 1. */
    using Work = std::function<ResultRecord(std::size_t job)>;
    /** Takes job \e job's record in the parent; \e failure is "" when the job ran to its end. */
    using Finished = std::function<void(std::size_t job, ResultRecord record, const std::string &failure)>;

    /** A pool that runs at most \e maxRunning jobs at a time (1 when given 0). */
    explicit EpisodePool(std::size_t maxRunning);

    std::size_t maxRunning() const
    {
        return maxRunning_;
    }

    /** Runs the jobs 0 ... \e jobs - 1 and returns when every one has finished. Throws ompl_replan::Exception when
        no pipe or process can be made, or poll() fails. */
    void run(std::size_t jobs, const Work &work, const Finished &finished) const;

private:
    std::size_t maxRunning_;
};
}  // namespace ompl_replan::tools

#endif
