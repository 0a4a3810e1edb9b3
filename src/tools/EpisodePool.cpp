// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/tools/EpisodePool.h"

#include "ompl_replan/Exception.h"

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <vector>

namespace ompl_replan::tools
{
namespace
{
/** Forks a child with a pipe to the parent: the child writes to fds[1], the parent reads fds[0] (each end is closed
    on the side that does not use it in the child). stdout and stderr are flushed first, or the child would print the
    parent's buffered lines again. Returns the child's pid, 0 in the child. */
pid_t forkWithPipe(int fds[2])
{
    if (pipe(fds) != 0)
        throw Exception("pipe failed");
    std::fflush(stdout);
    std::fflush(stderr);
    const pid_t pid = fork();
    if (pid < 0)
        throw Exception("fork failed");
    if (pid == 0)
        close(fds[0]);
    return pid;
}

/** Waits for the child \e pid; its status as waitpid() gives it (-1 if it could not be waited for). */
int waitFor(pid_t pid)
{
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            return -1;
    return status;
}

/** In the child: runs \e work, writes what it returned to \e fd and exits (0, or 1 when \e work threw or the text
    could not be written). Never returns. */
[[noreturn]] void childMain(const std::function<std::string()> &work, int fd)
{
    std::string text;
    try
    {
        text = work();
    }
    catch (...)
    {
        _exit(1);
    }
    std::size_t written = 0;
    while (written < text.size())
    {
        const ssize_t n = write(fd, text.data() + written, text.size() - written);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            _exit(1);
        written += static_cast<std::size_t>(n);
    }
    close(fd);
    _exit(0);
}
}  // namespace

std::string encodeRecord(const ResultRecord &record)
{
    std::string line;
    for (const auto &[k, v] : record)
    {
        std::string clean = v;
        std::replace(clean.begin(), clean.end(), '\t', ' ');
        std::replace(clean.begin(), clean.end(), '\n', ' ');
        line += k + "=" + clean + "\t";
    }
    return line + "\n";
}

ResultRecord decodeRecord(const std::string &line)
{
    ResultRecord r;
    std::stringstream in(line);
    std::string item;
    while (std::getline(in, item, '\t'))
    {
        const auto eq = item.find('=');
        if (eq != std::string::npos)
            r.emplace_back(item.substr(0, eq), item.substr(eq + 1));
    }
    return r;
}

std::string processFailure(const std::string &what, int status)
{
    if (status == -1)
        return what + " could not be waited for";
    if (WIFSIGNALED(status))
        return what + " was killed by signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) +
               ")";
    if (!WIFEXITED(status))
        return what + " ended with status " + std::to_string(status);
    if (WEXITSTATUS(status) != 0)
        return what + " exited with status " + std::to_string(WEXITSTATUS(status));
    return "";
}

ChildProcessResult runInChildProcess(const std::function<std::string()> &work)
{
    int fds[2];
    const pid_t pid = forkWithPipe(fds);
    if (pid == 0)
        childMain(work, fds[1]);
    close(fds[1]);
    ChildProcessResult result;
    char buffer[4096];
    ssize_t n;
    while ((n = read(fds[0], buffer, sizeof(buffer))) != 0)
        if (n > 0)
            result.output.append(buffer, static_cast<std::size_t>(n));
        else if (errno != EINTR)
            break;
    close(fds[0]);
    result.status = waitFor(pid);
    return result;
}

EpisodePool::EpisodePool(std::size_t maxRunning) : maxRunning_(std::max<std::size_t>(maxRunning, 1))
{
}

void EpisodePool::run(std::size_t jobs, const Work &work, const Finished &finished) const
{
    struct Running
    {
        pid_t pid;
        int fd;
        std::size_t job;
        std::string buffer;
    };
    std::vector<Running> running;
    std::size_t next = 0, done = 0;
    while (done < jobs)
    {
        while (running.size() < maxRunning_ && next < jobs)
        {
            int fds[2];
            const pid_t pid = forkWithPipe(fds);
            if (pid == 0)
                childMain([&] { return encodeRecord(work(next)); }, fds[1]);
            close(fds[1]);
            running.push_back({pid, fds[0], next, ""});
            ++next;
        }
        std::vector<pollfd> polls;
        for (const auto &r : running)
            polls.push_back({r.fd, POLLIN, 0});
        if (poll(polls.data(), polls.size(), -1) < 0)
        {
            if (errno != EINTR)
                throw Exception("poll failed");
            continue;
        }
        for (std::size_t i = 0; i < running.size();)
        {
            if (!(polls[i].revents & (POLLIN | POLLHUP | POLLERR)))
            {
                ++i;
                continue;
            }
            char buffer[8192];
            const ssize_t n = read(running[i].fd, buffer, sizeof(buffer));
            if (n > 0 || (n < 0 && errno == EINTR))
            {
                running[i].buffer.append(buffer, static_cast<std::size_t>(std::max<ssize_t>(n, 0)));
                ++i;
                continue;
            }
            close(running[i].fd);
            ResultRecord record = decodeRecord(running[i].buffer);
            std::string failure = processFailure("the episode process", waitFor(running[i].pid));
            if (failure.empty() && (running[i].buffer.empty() || running[i].buffer.back() != '\n' ||
                                    record.size() != resultColumns().size()))
                failure = "the episode process sent no complete result";
            if (!failure.empty())
                record.clear();
            const std::size_t job = running[i].job;
            polls.erase(polls.begin() + static_cast<std::ptrdiff_t>(i));
            running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
            ++done;
            finished(job, std::move(record), failure);
        }
    }
}
}  // namespace ompl_replan::tools
