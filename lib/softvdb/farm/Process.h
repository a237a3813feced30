#pragma once
/// @file Process.h
/// @brief Running a command-line tool (sbatch, squeue) and reading what it
/// printed: the farm's only way to talk to the scheduler.

#include <string>
#include <vector>

namespace softvdb {

struct ProcessResult
{
    int exitCode = -1; ///< the exit status; 128 + N when killed by signal N
    std::string out;   ///< what it printed on stdout
    std::string err;   ///< and on stderr
};

/// Runs argv[0] (looked up on PATH) with the arguments, no shell, and waits
/// for it; `input` is its standard input (empty: /dev/null). Throws IoError
/// when it cannot be started (not installed).
ProcessResult runProcess(const std::vector<std::string>& argv, const std::string& input = {});

/// Whether `program` is an executable on PATH.
bool onPath(const std::string& program);

/// This process's executable, by its absolute path (/proc/self/exe).
std::string currentExecutable();

} // namespace softvdb
