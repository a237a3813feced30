#include "softvdb/core/Memory.h"

#include <unistd.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <sstream>

namespace softvdb {

double defaultMemoryLimitBytes()
{
    const long pages = sysconf(_SC_PHYS_PAGES);
    const long pageSize = sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || pageSize <= 0) return 8.0 * (1ull << 30);
    return 0.75 * double(pages) * double(pageSize);
}

double memoryLimitBytes(double maxMemoryBytes)
{
    return maxMemoryBytes > 0.0 ? maxMemoryBytes : defaultMemoryLimitBytes();
}

MemoryLimitError memoryLimitError(const std::string& what, double neededBytes, double limitBytes,
                                  const std::string& detail, const std::string& hint)
{
    std::ostringstream message;
    message.precision(3);
    message << "the " << what << " would need about " << neededBytes / double(1ull << 30) << " GiB";
    if (!detail.empty()) message << " (" << detail << ")";
    message << ", more than the limit of " << limitBytes / double(1ull << 30) << " GiB";
    return MemoryLimitError(message.str(), neededBytes, limitBytes, hint);
}

void checkMemory(const std::string& what, double neededBytes, double maxMemoryBytes, const std::string& detail,
                 const std::string& hint)
{
    const double limit = memoryLimitBytes(maxMemoryBytes);
    if (neededBytes > limit) throw memoryLimitError(what, neededBytes, limit, detail, hint);
}

void returnFreedMemory()
{
#if defined(__GLIBC__)
    ::malloc_trim(0);
#endif
}

} // namespace softvdb
