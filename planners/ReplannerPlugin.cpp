// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/planners/ReplannerPlugin.h"

#include "ompl_replan/Exception.h"

#include <dlfcn.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <mutex>

namespace ompl_replan::planners
{
namespace
{
using EntryPoint = unsigned int (*)(unsigned int, void *);

/** The plugins loaded so far (canonical path to the names they registered), and the lock that makes loading one
    at a time. The handles are never closed: the registered allocators run the plugins' code. */
struct LoadedPlugins
{
    std::mutex mutex;
    std::map<std::string, std::vector<std::string>> names;
};

LoadedPlugins &loadedPlugins()
{
    static LoadedPlugins instance;
    return instance;
}

[[noreturn]] void fail(const std::string &file, const std::string &what)
{
    throw Exception("loadReplannerPlugin", "plugin '" + file + "': " + what);
}

std::string lastDlError()
{
    const char *error = dlerror();
    return error ? error : "unknown error";
}
}  // namespace

void PluginRegistrar::add(const std::string &name, ReplannerAllocator allocator)
{
    if (name.empty())
        throw Exception("PluginRegistrar", "a replanner needs a non-empty name");
    if (!allocator)
        throw Exception("PluginRegistrar", "no allocator given for replanner '" + name + "'");
    if (std::any_of(replanners_.begin(), replanners_.end(), [&](const auto &r) { return r.first == name; }))
        throw Exception("PluginRegistrar", "replanner '" + name + "' added twice");
    replanners_.emplace_back(name, std::move(allocator));
}

std::vector<std::string> loadReplannerPlugin(const std::string &file)
{
    namespace fs = std::filesystem;
    std::error_code error;
    const fs::file_status status = fs::status(file, error);
    if (!fs::exists(status))
        fail(file, "no such file");
    if (fs::is_directory(status))
        fail(file, "is a directory, not a shared library");
    const std::string path = fs::canonical(file, error).string();
    if (error)
        fail(file, error.message());

    LoadedPlugins &loaded = loadedPlugins();
    std::lock_guard<std::mutex> lock(loaded.mutex);
    const auto known = loaded.names.find(path);
    if (known != loaded.names.end())
        return known->second;

    dlerror();  // clear
    void *handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle)
        fail(file, "cannot load it: " + lastDlError());
    auto entry = reinterpret_cast<EntryPoint>(dlsym(handle, OMPL_REPLAN_PLUGIN_ENTRY_POINT));
    if (!entry)
    {
        const std::string why = lastDlError();
        dlclose(handle);  // none of its code has run
        fail(file, "not an ompl_replan plugin: it has no entry point " OMPL_REPLAN_PLUGIN_ENTRY_POINT
                   " (define it with OMPL_REPLAN_PLUGIN() of ompl_replan/planners/ReplannerPlugin.h): " +
                       why);
    }

    // From here on the handle stays open, whatever happens: the plugin's code has run.
    PluginRegistrar registrar;
    unsigned int abi = 0;
    try
    {
        abi = entry(OMPL_REPLAN_PLUGIN_ABI_VERSION, &registrar);
    }
    catch (const std::exception &e)
    {
        fail(file, std::string("its entry point threw: ") + e.what());
    }
    catch (...)
    {
        fail(file, "its entry point threw an exception that is not a std::exception");
    }
    if (abi != OMPL_REPLAN_PLUGIN_ABI_VERSION)
        fail(file, "built against ompl_replan plugin ABI version " + std::to_string(abi) +
                       ", but this library has version " + std::to_string(OMPL_REPLAN_PLUGIN_ABI_VERSION) +
                       "; rebuild it against this ompl_replan");

    const std::vector<std::string> registered = registeredReplanners();
    std::vector<std::string> names;
    for (const auto &replanner : registrar.getReplanners())
    {
        if (std::find(registered.begin(), registered.end(), replanner.first) != registered.end())
            fail(file, "replanner '" + replanner.first + "' is registered already (by the library or another plugin)");
        names.push_back(replanner.first);
    }
    for (const auto &replanner : registrar.getReplanners())
        registerReplanner(replanner.first, replanner.second);
    loaded.names.emplace(path, names);
    return names;
}
}  // namespace ompl_replan::planners
