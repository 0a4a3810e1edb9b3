// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/tools/BenchmarkOutput.h"

#include "ompl_replan/Exception.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <sstream>

namespace ompl_replan::tools
{
void makeDirectories(const std::string &path)
{
    std::string partial;
    std::stringstream in(path);
    std::string part;
    if (!path.empty() && path[0] == '/')
        partial = "/";
    while (std::getline(in, part, '/'))
    {
        if (part.empty())
            continue;
        partial += part + "/";
        if (mkdir(partial.c_str(), 0755) != 0 && errno != EEXIST)
            throw Exception("cannot create folder " + partial + ": " + std::strerror(errno));
    }
    struct stat info;
    if (stat(path.c_str(), &info) != 0 || !S_ISDIR(info.st_mode))
        throw Exception("cannot create folder " + path + ": a file of that name is in the way");
    std::string probe = path + "/.ompl_replan_benchmark_XXXXXX";
    const int fd = mkstemp(probe.data());
    if (fd < 0)
        throw Exception("cannot write in folder " + path + ": " + std::strerror(errno));
    close(fd);
    unlink(probe.c_str());
}

void checkWritable(const std::string &file)
{
    struct stat info;
    if (stat(file.c_str(), &info) != 0)
        return;
    if (!S_ISREG(info.st_mode))
        throw Exception("cannot write " + file + ": it exists and is not a regular file");
    if (access(file.c_str(), W_OK) != 0)
        throw Exception("cannot write " + file + ": " + std::strerror(errno));
}

std::string resultFileName(const std::string &scenario)
{
    std::string out = scenario.substr(0, MAX_RESULT_FILE_NAME);
    for (char &c : out)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.')
            c = '_';
    if (!out.empty() && out[0] == '.')
        out[0] = '_';
    return out;
}

std::vector<std::string> resultFiles(const std::string &dir, const std::string &fileName)
{
    return {dir + "/results.json", dir + "/results.csv", dir + "/" + fileName + ".log"};
}

void prepareResultFolder(const std::string &dir, const std::string &fileName)
{
    makeDirectories(dir);
    for (const auto &file : resultFiles(dir, fileName))
        checkWritable(file);
}

std::string writeResults(const std::string &dir, const std::string &scenario, const std::vector<ResultRecord> &records,
                         double timeLimit)
{
    std::string failed;
    const auto files = resultFiles(dir, resultFileName(scenario));
    const std::vector<std::function<void()>> writers = {
        [&] { writeJson(files[0], records); },
        [&] { writeCsv(files[1], records); },
        [&] { writeOmplLog(files[2], scenario, records, timeLimit); },
    };
    for (const auto &write : writers)
    {
        try
        {
            write();
        }
        catch (const std::exception &e)
        {
            failed += std::string(failed.empty() ? "" : "; ") + e.what();
        }
    }
    return failed;
}
}  // namespace ompl_replan::tools
