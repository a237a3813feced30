#pragma once
/// @file Text.h
/// @brief Small text helpers for messages a user reads: one line always,
/// counts with the right plural, and the nearest valid name for a typo.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace softvdb {

/// `text` with every control character (a newline, a tab, an escape
/// sequence's ESC, DEL) written as \n, \t, \r or \xNN, so an echoed value or
/// path cannot break a one-line message or drive a terminal.
std::string escapeControl(std::string_view text);

/// A library's message made fit for one line of ours: runs of white space
/// (OpenVDB pads some with thousands of spaces) become one space, the ends
/// are trimmed, and past `limit` bytes the rest becomes " …".
std::string briefMessage(std::string_view text, std::size_t limit = 200);

/// The characters (code points) of UTF-8 text, or nothing when it is not
/// valid UTF-8 (a stray byte, an overlong form, a surrogate, past U+10FFFF).
std::optional<std::size_t> utf8Characters(std::string_view text);

/// "1 sample", "4 samples": `count` and `noun`, with an s unless count is 1.
std::string plural(std::size_t count, std::string_view noun);

/// Whether `text` is a number as a person writes one: decimal digits with
/// an optional sign, point and exponent, or inf/infinity/nan in any case,
/// spaces around it allowed. strtod takes hex ("0x10") as well; this does not.
bool isDecimalNumber(std::string_view text);

/// The extension of a path's last component, from its last dot, in lower
/// case (".ply" for "Fluid.PLY"); "" where it has none.
std::string lowerExtension(std::string_view path);

/// The candidate closest to `word` by edit distance, if it is close enough
/// to be a typo of it (at most a third of its letters changed); "" otherwise.
std::string closestName(std::string_view word, const std::vector<std::string>& candidates);

} // namespace softvdb
