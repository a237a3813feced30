#pragma once
/// @file SharedFolder.h
/// @brief Who else may change a folder's entries: what writes into shared
/// output and log folders checks before it trusts a name there.
#include <string>

namespace softvdb {

/// Whether users other than this one may create, rename and remove entries
/// in the folder at `path` (followed if a link): it is writable by every
/// user, or by a group other than the user's own private one (the primary
/// group, no members listed, as Debian makes one per user). The sticky bit
/// is not weighed here; false for what is no folder.
bool othersMayWrite(const std::string& path);

/// Whether the folder at `path` has the sticky bit (only an entry's owner,
/// or the folder's, may rename or remove it).
bool isSticky(const std::string& path);

/// Throws IoError when a link on the way to `folder` (a path as given, each
/// of its components resolved in turn) sits in a folder other users may
/// write and belongs to one of them, unless the folder is sticky and the
/// link its owner's: the rule of Linux's fs.protected_symlinks, kept here
/// whatever that setting is, so that nobody can point another user's output
/// into a folder of their choosing.
void refuseForeignLinks(const std::string& folder, const std::string& forOutput);

} // namespace softvdb
