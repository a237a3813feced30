#pragma once
/// @file Memory.h
/// @brief The memory limit every input-sized allocation is checked against,
/// before it is made, and the one error that refuses it.

#include "softvdb/core/Error.h"

#include <string>

namespace softvdb {

/// Thrown when work would need more memory than the limit allows.
class MemoryLimitError : public InputError
{
public:
    MemoryLimitError(const std::string& message, double neededBytes, double limitBytes)
        : InputError(message), mNeeded(neededBytes), mLimit(limitBytes) {}
    double neededBytes() const { return mNeeded; }
    double limitBytes() const { return mLimit; }

private:
    double mNeeded, mLimit;
};

/// Default memory limit: three quarters of physical memory, in bytes.
double defaultMemoryLimitBytes();

/// The limit in force: `maxMemoryBytes`, or the default when it is 0.
double memoryLimitBytes(double maxMemoryBytes);

/// The refusal, worded once: "the WHAT would need about X GiB (DETAIL), more
/// than the limit of Y GiB". `detail` may be empty.
MemoryLimitError memoryLimitError(const std::string& what, double neededBytes, double limitBytes,
                                  const std::string& detail);

/// Throws memoryLimitError(...) when neededBytes exceeds the limit in force.
void checkMemory(const std::string& what, double neededBytes, double maxMemoryBytes, const std::string& detail);

} // namespace softvdb
