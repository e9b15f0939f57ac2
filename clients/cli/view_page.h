#pragma once
/// @file The page `uvd view` serves: one HTML file with its style and script inline (no
/// external assets), polling the viewer's `state` JSON and loading its `frame` and `thumb`
/// images.

namespace uvd::cli {

/// The page, UTF-8 HTML.
extern const char* const kViewPage;

}  // namespace uvd::cli
