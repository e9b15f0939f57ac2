#pragma once
/// @file Times as people write them: HH:MM:SS.mmm timecodes (PySceneDetect's), and the times
/// --start and --end accept.

#include <string>

namespace uvd::cli {

/// `seconds` as HH:MM:SS.mmm, rounded to the millisecond (hours grow past 99 if need be).
/// Negative or non-finite values are not times: std::invalid_argument.
std::string timecode(double seconds);

/// Parses a time: seconds ("12", "12.5", "12.5s") or a timecode ("HH:MM:SS[.mmm]",
/// "MM:SS[.mmm]"). Throws std::invalid_argument saying what is expected.
double parse_time(const std::string& text);

}  // namespace uvd::cli
