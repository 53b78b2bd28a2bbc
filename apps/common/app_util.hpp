#pragma once
/// \file
/// Small helpers shared by the apps: the LCM URL, locating the repository and the executables.
/// (Command-line helpers: cli.hpp; JSON files: json_file.hpp.)
#include <cstdint>
#include <string>

namespace perceptive::app {

/// Default LCM URL of the protocol: $LCM_DEFAULT_URL if set and non-empty, else
/// "udpm://239.255.76.67:7667?ttl=0".
std::string defaultLcmUrl();

/// Absolute path of the running executable (/proc/self/exe), "" if unknown.
std::string executablePath();
/// Directory part of a path ("." if none).
std::string dirName(const std::string& path);
/// True if `path` names an existing regular file that is executable by us.
bool isExecutableFile(const std::string& path);
/// True if `path` names an existing file or directory.
bool pathExists(const std::string& path);

/// The repository root: the first of `start_dir` and its ancestors that holds config/robot.yaml and
/// models/anymal_c; "" if none does.
std::string findRepoRoot(const std::string& start_dir);
/// findRepoRoot from the executable's directory, then from the current directory; "" if neither.
std::string defaultRepoRoot();
/// `path` itself if absolute, else `repo`/`path` (config files name repository-relative paths).
std::string repoPath(const std::string& repo, const std::string& path);
/// Installs `handler` for SIGINT and SIGTERM (sigaction, empty mask): the apps' stop request.
void installStopHandler(void (*handler)(int));
/// CLOCK_MONOTONIC in nanoseconds (the apps' wall-clock timing).
std::int64_t monotonicNs() noexcept;
/// The apps' "first bad input of a kind" report: prints `line` and a newline to stderr once, the first
/// time `count` > 0 (`reported` remembers it); later ones are only counted.
void reportFirst(bool& reported, std::uint64_t count, const std::string& line);

}  // namespace perceptive::app
