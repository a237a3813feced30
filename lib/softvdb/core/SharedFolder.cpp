#include "softvdb/core/SharedFolder.h"

#include "softvdb/core/Error.h"

#include <grp.h>
#include <sys/stat.h>
#include <unistd.h>

namespace softvdb {

namespace {

bool othersMayWrite(const struct stat& st)
{
    if (!S_ISDIR(st.st_mode)) return false;
    if (st.st_mode & S_IWOTH) return true;
    if (!(st.st_mode & S_IWGRP)) return false;
    const struct group* g = ::getgrgid(st.st_gid);
    const bool privateGroup = st.st_gid == ::getegid() && g != nullptr && g->gr_mem[0] == nullptr;
    return !privateGroup;
}

} // namespace

bool othersMayWrite(const std::string& path)
{
    struct stat st;
    return ::stat(path.c_str(), &st) == 0 && othersMayWrite(st);
}

bool isSticky(const std::string& path)
{
    struct stat st;
    return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode) && (st.st_mode & S_ISVTX);
}

void refuseForeignLinks(const std::string& folder, const std::string& forOutput)
{
    // Prefixes of the path, one component longer each time: "a", "a/b", …
    std::string parent = folder.empty() || folder[0] != '/' ? "." : "/";
    std::size_t at = 0;
    while (at < folder.size()) {
        while (at < folder.size() && folder[at] == '/') ++at;
        if (at >= folder.size()) break;
        const std::size_t end = folder.find('/', at);
        const std::string prefix = folder.substr(0, end == std::string::npos ? folder.size() : end);
        at = end == std::string::npos ? folder.size() : end;
        struct stat link, in;
        if (::lstat(prefix.c_str(), &link) == 0 && S_ISLNK(link.st_mode) && link.st_uid != ::geteuid()
            && ::stat(parent.c_str(), &in) == 0 && othersMayWrite(in)
            && !((in.st_mode & S_ISVTX) && link.st_uid == in.st_uid)) {
            throw IoError("cannot write " + forOutput + ": " + prefix
                          + " is a link another user made in a folder others may write; it is not followed");
        }
        parent = prefix;
    }
}

} // namespace softvdb
