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
    MemoryLimitError(const std::string& message, double neededBytes, double limitBytes, std::string hint = kVoxelHint)
        : InputError(message)
        , mNeeded(neededBytes)
        , mLimit(limitBytes)
        , mHint(std::move(hint))
    {}
    double neededBytes() const { return mNeeded; }
    double limitBytes() const { return mLimit; }
    /// What the user can change, for front ends to append.
    const std::string& hint() const { return mHint; }

    static constexpr const char* kVoxelHint = "raise --voxel-size or --max-memory";
    static constexpr const char* kImageHint = "lower --resolution or raise --max-memory";

private:
    double mNeeded, mLimit;
    std::string mHint;
};

/// Default memory limit: three quarters of physical memory, in bytes.
double defaultMemoryLimitBytes();

/// The limit in force: `maxMemoryBytes`, or the default when it is 0.
double memoryLimitBytes(double maxMemoryBytes);

/// The refusal, worded once: "the WHAT would need about X GiB (DETAIL), more
/// than the limit of Y GiB". `detail` may be empty.
MemoryLimitError memoryLimitError(const std::string& what, double neededBytes, double limitBytes,
                                  const std::string& detail, const std::string& hint = MemoryLimitError::kVoxelHint);

/// Throws memoryLimitError(...) when neededBytes exceeds the limit in force.
void checkMemory(const std::string& what, double neededBytes, double maxMemoryBytes, const std::string& detail,
                 const std::string& hint = MemoryLimitError::kVoxelHint);

/// Hands the heap's free pages back to the system (glibc's malloc_trim):
/// after a stage frees a structure of many small blocks, such as a grid's
/// leaves allocated by every thread, so that the next stage's allocations do
/// not stack on memory nobody uses. Nothing elsewhere.
void returnFreedMemory();

} // namespace softvdb
