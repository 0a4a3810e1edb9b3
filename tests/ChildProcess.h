// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Runs a function in a forked child and brings its result back: OMPL's random generators cannot be re-seeded inside
// a process, so tests that compare two seeded runs make each one in a copy of the process taken before any of them.
#ifndef OMPL_REPLAN_TESTS_CHILD_PROCESS_
#define OMPL_REPLAN_TESTS_CHILD_PROCESS_

#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace ompl_replan::test
{
/** The bytes \e run returned in a forked child (a copy of this process), or nothing when the fork failed, \e run
    threw or the child did not exit normally. */
inline std::optional<std::string> bytesFromChild(const std::function<std::string()> &run)
{
    int fds[2];
    if (pipe(fds) != 0)
        return std::nullopt;
    const pid_t pid = fork();
    if (pid == 0)
    {
        close(fds[0]);
        int code = 1;
        try
        {
            const std::string out = run();
            std::size_t written = 0;
            ssize_t n = 0;
            while (written < out.size() && (n = write(fds[1], out.data() + written, out.size() - written)) > 0)
                written += static_cast<std::size_t>(n);
            code = written == out.size() ? 0 : 1;
        }
        catch (...)
        {
        }
        close(fds[1]);
        _exit(code);
    }
    close(fds[1]);
    std::string bytes;
    char buffer[65536];
    ssize_t n = 0;
    while (pid > 0 && (n = read(fds[0], buffer, sizeof buffer)) > 0)
        bytes.append(buffer, static_cast<std::size_t>(n));
    close(fds[0]);
    int status = 0;
    if (pid > 0)
        waitpid(pid, &status, 0);
    if (pid <= 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return std::nullopt;
    return bytes;
}

/** The value \e run returned in a forked child, for a trivially copyable type. */
template <typename T>
std::optional<T> valueFromChild(const std::function<T()> &run)
{
    static_assert(std::is_trivially_copyable_v<T>, "the value crosses the pipe as its bytes");
    const auto bytes = bytesFromChild(
        [&]
        {
            const T value = run();
            return std::string(reinterpret_cast<const char *>(&value), sizeof value);
        });
    if (!bytes || bytes->size() != sizeof(T))
        return std::nullopt;
    T value;
    std::memcpy(&value, bytes->data(), sizeof value);
    return value;
}

/** The numbers \e run returned in a forked child. */
inline std::optional<std::vector<double>> numbersFromChild(const std::function<std::vector<double>()> &run)
{
    const auto bytes = bytesFromChild(
        [&]
        {
            const std::vector<double> out = run();
            return std::string(reinterpret_cast<const char *>(out.data()), out.size() * sizeof(double));
        });
    if (!bytes || bytes->size() % sizeof(double) != 0)
        return std::nullopt;
    std::vector<double> out(bytes->size() / sizeof(double));
    std::memcpy(out.data(), bytes->data(), bytes->size());
    return out;
}
}  // namespace ompl_replan::test

#endif
